"""mpiexec -n N pvbatch mpi_tet.py MODDIR INPUT OUT.pvtu [PROPERTY=VALUE ...]: BioMesh Labels To
Tets on N ranks, with the filter's properties set as given (numbers).

pvpython mpi_tet.py MODDIR INPUT OUT.pvtu --connect=PORT: the same on the ranks of a pvserver
listening on PORT, the GUI's way (Connect, then the plugin loaded on client and server).

Each rank meshes one block of the volume (the filter's pieces); the .pvtu holds one piece per rank
with GlobalPointIds that agree where the pieces meet. Prints the cells and points ParaView reports
for the whole distributed mesh.
"""
import sys

moddir, spec, out = sys.argv[1:4]
args = sys.argv[4:]
sys.path.insert(0, moddir)
import biomesh3d  # noqa: E402
import paraview.simple as S  # noqa: E402

for a in [a for a in args if a.startswith("--connect=")]:
    S.Connect("localhost", int(a.split("=", 1)[1]))
    args.remove(a)
biomesh3d.load_plugin()  # (on the server too when connected)
src = biomesh3d.open_labels(spec)
tet = S.BioMeshLabelsToTets(Input=src)
for kv in args:
    k, v = kv.split("=", 1)
    setattr(tet, k, float(v))
tet.UpdatePipeline()
info = tet.GetDataInformation()
print("mesh: %d cells, %d points" % (info.GetNumberOfCells(), info.GetNumberOfPoints()))
if info.GetNumberOfCells() == 0:
    sys.exit(1)  # (pvbatch turns this into an MPI abort: the job ends with a non-zero code)
S.SaveData(out, proxy=tet)
