"""Where the worst tets of a mesh sit: `pvpython worst_tets.py MESH.vtu [N]` prints the N tets of
smallest scaled Jacobian (Verdict, through vtkMeshQuality), each with its smallest dihedral
angle, centroid, Material and the materials of every tet around its four nodes (so a tet at a
junction of four materials lists four). Used by bench_corpus.py --worst N; needs VTK (pvpython).
"""
import math
import sys

from vtkmodules.vtkCommonCore import vtkIdList
from vtkmodules.vtkFiltersVerdict import vtkMeshQuality
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader


def main():
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(sys.argv[1])
    reader.Update()
    mesh = reader.GetOutput()
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    q = vtkMeshQuality()
    q.SetInputData(mesh)
    q.SetTetQualityMeasureToScaledJacobian()
    q.Update()
    sj = q.GetOutput().GetCellData().GetArray("Quality")
    mat = mesh.GetCellData().GetArray("Material")
    mesh.BuildLinks()
    worst = sorted(range(mesh.GetNumberOfCells()), key=sj.GetValue)[:n]
    for c in worst:
        ids = vtkIdList()
        mesh.GetCellPoints(c, ids)
        p = [mesh.GetPoint(ids.GetId(k)) for k in range(4)]
        centroid = [sum(x[a] for x in p) / 4 for a in range(3)]
        around = set()
        for k in range(4):
            cells = vtkIdList()
            mesh.GetPointCells(ids.GetId(k), cells)
            around |= {int(mat.GetValue(cells.GetId(t))) for t in range(cells.GetNumberOfIds())}
        print("SJ %.4f  min dihedral %5.2f  centroid (%.2f, %.2f, %.2f)  material %d  around %s" % (
            sj.GetValue(c), min_dihedral(p), centroid[0], centroid[1], centroid[2], int(mat.GetValue(c)),
            "|".join(str(m) for m in sorted(around))))


def min_dihedral(p):
    """Smallest dihedral angle of tet p (degrees), from the face normals."""
    def sub(a, b):
        return [a[i] - b[i] for i in range(3)]

    def cross(a, b):
        return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

    def unit(a):
        length = math.sqrt(sum(x * x for x in a)) or 1.0
        return [x / length for x in a]
    faces = [(1, 2, 3), (0, 3, 2), (0, 1, 3), (0, 2, 1)]
    normals = [unit(cross(sub(p[b], p[a]), sub(p[c], p[a]))) for a, b, c in faces]
    best = 180.0
    for i in range(4):
        for j in range(i + 1, 4):
            d = max(-1.0, min(1.0, sum(normals[i][k] * normals[j][k] for k in range(3))))
            best = min(best, 180.0 - math.degrees(math.acos(d)))
    return best


if __name__ == "__main__":
    main()
