"""mpiexec -n N pvbatch mpi_tet.py MODDIR INPUT OUT.pvtu: BioMesh Labels To Tets on N ranks.

Each rank meshes one block of the volume (the filter's pieces); the .pvtu holds one piece per rank
with GlobalPointIds that agree where the pieces meet. Prints the cells and points ParaView reports
for the whole distributed mesh.
"""
import sys

moddir, spec, out = sys.argv[1:4]
sys.path.insert(0, moddir)
import biomesh3d  # noqa: E402
import paraview.simple as S  # noqa: E402

biomesh3d.load_plugin()
src = biomesh3d.open_labels(spec)
tet = S.BioMeshLabelsToTets(Input=src)
tet.UpdatePipeline()
info = tet.GetDataInformation()
print("mesh: %d cells, %d points" % (info.GetNumberOfCells(), info.GetNumberOfPoints()))
S.SaveData(out, proxy=tet)
