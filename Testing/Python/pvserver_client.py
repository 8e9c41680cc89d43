"""pvpython pvserver_client.py MODDIR INPUT OUT.pvtu PORT: the GUI's way of running BioMesh Labels
To Tets on an MPI pvserver (Connect, then the plugin loaded on client and server), from pvpython.
"""
import sys, time
moddir, spec, out = sys.argv[1:4]
sys.path.insert(0, moddir)
import paraview.simple as S
S.Connect("localhost", int(sys.argv[4]))
import biomesh3d
biomesh3d.load_plugin()  # (loads on the server too, when it can)
src = biomesh3d.open_labels(spec)
tet = S.BioMeshLabelsToTets(Input=src)
tet.UpdatePipeline()
info = tet.GetDataInformation()
print("server mesh: %d cells, %d points" % (info.GetNumberOfCells(), info.GetNumberOfPoints()))
S.SaveData(out, proxy=tet)
print("saved", out)
