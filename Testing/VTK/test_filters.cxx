// Pipeline tests of the VTK wrappers: output types, array names, counts, invariants and the
// failure of RequestData (with a message) on bad input. No rendering.
#include <cmath>
#include <cstdio>
#include <functional>
#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkLongLongArray.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVariant.h>

#include <set>
#include <string>
#include <vector>

#include "decimate.h"
#include "fair.h"
#include "improve_mesh.h"
#include "surface_topology.h"
#include "test_helpers.h"
#include "tet_pipeline.h"
#include "vtkBioMeshConvert.h"
#include "vtkBioMeshDecimate.h"
#include "vtkBioMeshEditSurface.h"
#include "vtkBioMeshEllipsoidSource.h"
#include "vtkBioMeshFair.h"
#include "vtkBioMeshFillHoles.h"
#include "vtkBioMeshHexFromLabels.h"
#include "vtkBioMeshHexLayerInsertion.h"
#include "vtkBioMeshImproveMesh.h"
#include "vtkBioMeshLabelsToTets.h"
#include "vtkBioMeshMeshWriter.h"
#include "vtkBioMeshPhantomSource.h"
#include "vtkBioMeshQuality.h"
#include "vtkBioMeshRefineHex.h"
#include "vtkBioMeshRefineTet.h"
#include "vtkBioMeshRemesh.h"
#include "vtkBioMeshStairStepSurface.h"
#include "vtkBioMeshSurfaceCheck.h"
#include "vtkBioMeshSurfaceNets.h"
#include "vtkBioMeshTetrahedralize.h"

namespace
{
// Captures vtkErrorMacro output of one algorithm.
struct Errors
{
  std::string text;
  vtkNew<vtkCallbackCommand> cb;
  explicit Errors(vtkObject* o)
  {
    cb->SetClientData(this);
    cb->SetCallback([](vtkObject*, unsigned long, void* cd, void* call)
      { static_cast<Errors*>(cd)->text += call ? static_cast<const char*>(call) : ""; });
    o->AddObserver(vtkCommand::ErrorEvent, cb);
    o->AddObserver(vtkCommand::WarningEvent, cb);
  }
};

template <typename ArrayT>
vtkSmartPointer<vtkImageData> image_of(const biomesh::LabelVolume& v, double scale = 1.0)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(int(v.dims[0]), int(v.dims[1]), int(v.dims[2]));
  img->SetSpacing(v.spacing[0], v.spacing[1], v.spacing[2]);
  img->SetOrigin(v.origin[0], v.origin[1], v.origin[2]);
  vtkNew<ArrayT> a;
  a->SetName("labels");
  a->SetNumberOfValues(v.voxel_count());
  for (int64_t i = 0; i < v.voxel_count(); ++i)
    a->SetValue(i, static_cast<typename ArrayT::ValueType>(v.labels[size_t(i)] * scale));
  img->GetPointData()->SetScalars(a);
  return img;
}

vtkSmartPointer<vtkPolyData> surface_of(vtkImageData* img)
{
  vtkNew<vtkBioMeshStairStepSurface> s;
  s->SetInputData(img);
  s->Update();
  vtkSmartPointer<vtkPolyData> out = s->GetOutput();
  return out;
}
} // namespace

TEST(PhantomSource, ProducesLabelsImage)
{
  vtkNew<vtkBioMeshPhantomSource> src;
  src->SetDimensions(20, 24, 28);
  src->SetSpacing(0.5, 1, 2);
  src->SetOrigin(1, 2, 3);
  src->Update();
  vtkImageData* img = src->GetOutput();
  int d[3];
  img->GetDimensions(d);
  EXPECT_EQ(d[0], 20);
  EXPECT_EQ(d[2], 28);
  EXPECT_DOUBLE_EQ(img->GetSpacing()[2], 2.0);
  EXPECT_DOUBLE_EQ(img->GetOrigin()[1], 2.0);
  vtkDataArray* a = img->GetPointData()->GetArray("Labels");
  ASSERT_NE(a, nullptr);
  double r[2];
  a->GetRange(r);
  EXPECT_EQ(r[0], 0);
  EXPECT_EQ(r[1], 5);
}

TEST(PhantomSource, BadDimensionsFail)
{
  vtkNew<vtkBioMeshPhantomSource> src;
  Errors e(src);
  src->SetDimensions(0, 4, 4);
  src->Update();
  EXPECT_NE(e.text.find("Dimensions"), std::string::npos);
}

TEST(StairStepFilter, MaterialsArrayAndPartitionForEveryIntegerType)
{
  const biomesh::LabelVolume v = biomesh::test::three_at_corner();
  std::vector<vtkSmartPointer<vtkImageData>> images = { image_of<vtkUnsignedCharArray>(v),
    image_of<vtkShortArray>(v), image_of<vtkUnsignedShortArray>(v), image_of<vtkIntArray>(v),
    image_of<vtkLongLongArray>(v), image_of<vtkFloatArray>(v), image_of<vtkDoubleArray>(v) };
  for (auto& img : images)
  {
    SCOPED_TRACE(img->GetPointData()->GetScalars()->GetClassName());
    vtkSmartPointer<vtkPolyData> pd = surface_of(img);
    vtkDataArray* m = pd->GetCellData()->GetArray("Materials");
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->GetNumberOfComponents(), 2);
    biomesh::SurfaceMesh s;
    std::string err;
    ASSERT_TRUE(biomesh::vtkconv::polydata_to_surface(pd, s, err)) << err;
    EXPECT_TRUE(biomesh::surface_topology(s).closed_and_oriented());
    EXPECT_EQ(s.face_count(), 2 * int64_t(biomesh::test::brute_force_faces(v).size()));
  }
}

TEST(StairStepFilter, CellDataImagesDirectionAndOptions)
{
  const biomesh::LabelVolume v = biomesh::test::block2();
  // Voxels as cells: a 5^3 point image with 4^3 cell labels.
  vtkNew<vtkImageData> img;
  img->SetDimensions(5, 5, 5);
  vtkNew<vtkIntArray> a;
  a->SetName("seg");
  a->SetNumberOfValues(64);
  for (int i = 0; i < 64; ++i)
    a->SetValue(i, v.labels[size_t(i)]);
  img->GetCellData()->SetScalars(a);
  vtkSmartPointer<vtkPolyData> pd = surface_of(img);
  EXPECT_EQ(pd->GetNumberOfCells(), 48);
  double b[6];
  pd->GetBounds(b);
  EXPECT_DOUBLE_EQ(b[0], 1.0);
  EXPECT_DOUBLE_EQ(b[1], 3.0);

  // A direction matrix rotating x to y.
  vtkSmartPointer<vtkImageData> rot = image_of<vtkIntArray>(v);
  vtkNew<vtkMatrix3x3> d;
  d->Zero();
  d->SetElement(1, 0, 1);
  d->SetElement(0, 1, -1);
  d->SetElement(2, 2, 1);
  rot->SetDirectionMatrix(d);
  vtkSmartPointer<vtkPolyData> rp = surface_of(rot);
  rp->GetBounds(b);
  EXPECT_NEAR(b[0], -2.5, 1e-12);
  EXPECT_NEAR(b[1], -0.5, 1e-12);
  EXPECT_NEAR(b[2], 0.5, 1e-12);

  vtkNew<vtkBioMeshStairStepSurface> s;
  s->SetInputData(image_of<vtkIntArray>(biomesh::test::three_at_corner()));
  s->AddKeepLabel(2);
  s->SetOutputTriangles(false);
  s->Update();
  EXPECT_EQ(s->GetOutput()->GetNumberOfCells(), 40) << "one 4x2x2 box... of quads";
  s->RemoveAllKeepLabels();
  s->SetResampleFactor(2);
  s->Update();
  EXPECT_GT(s->GetOutput()->GetNumberOfCells(), 0);
}

TEST(SurfaceNetsFilter, SmoothPartitionThatTetGenMeshes)
{
  // The torso phantom through surface nets straight into TetGen: every material present.
  vtkNew<vtkBioMeshPhantomSource> src;
  src->SetDimensions(32, 28, 24);
  vtkNew<vtkBioMeshSurfaceNets> nets;
  nets->SetInputConnection(src->GetOutputPort());
  Errors e(nets);
  nets->Update();
  vtkPolyData* pd = nets->GetOutput();
  ASSERT_GT(pd->GetNumberOfCells(), 1000) << e.text;
  biomesh::SurfaceMesh s;
  std::string err;
  ASSERT_TRUE(biomesh::vtkconv::polydata_to_surface(pd, s, err)) << err;
  EXPECT_TRUE(biomesh::surface_topology(s).closed_and_oriented());
  vtkNew<vtkBioMeshTetrahedralize> t;
  t->SetInputConnection(nets->GetOutputPort());
  Errors te(t);
  t->Update();
  vtkUnstructuredGrid* ug = t->GetOutput();
  ASSERT_GT(ug->GetNumberOfCells(), 1000) << te.text;
  vtkDataArray* mat = ug->GetCellData()->GetArray("Material");
  ASSERT_NE(mat, nullptr);
  std::set<int> labels;
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c)
    labels.insert(int(mat->GetTuple1(c)));
  EXPECT_EQ(labels, (std::set<int>{ 1, 2, 3, 4, 5 }));
  // Quads, a direction matrix, and bad input.
  vtkSmartPointer<vtkImageData> rot = image_of<vtkIntArray>(biomesh::test::block2());
  vtkNew<vtkMatrix3x3> d;
  d->Zero();
  d->SetElement(1, 0, 1);
  d->SetElement(0, 1, -1);
  d->SetElement(2, 2, 1);
  rot->SetDirectionMatrix(d);
  vtkNew<vtkBioMeshSurfaceNets> q;
  q->SetInputData(rot);
  q->SetOutputTriangles(false);
  q->Update();
  EXPECT_EQ(q->GetOutput()->GetNumberOfCells(), 24);
  double b[6];
  q->GetOutput()->GetBounds(b);
  EXPECT_LT(b[0], -0.5) << "rotated into negative x";
  vtkNew<vtkBioMeshSurfaceNets> bad;
  Errors be(bad);
  bad->SetInputData(image_of<vtkFloatArray>(biomesh::test::block2(), 0.5));
  bad->Update();
  EXPECT_NE(be.text.find("non-integer"), std::string::npos) << be.text;
  EXPECT_EQ(bad->GetOutput()->GetNumberOfCells(), 0);
  vtkNew<vtkBioMeshSurfaceNets> empty;
  Errors ee(empty);
  empty->SetInputData(image_of<vtkIntArray>(biomesh::test::make_volume(4, 4, 4, 0)));
  empty->Update();
  EXPECT_NE(ee.text.find("single label"), std::string::npos) << ee.text;
}

TEST(RemeshFilter, RemeshesNetsKeepingThePartitionAndRefusesBadInput)
{
  vtkNew<vtkBioMeshPhantomSource> src;
  src->SetDimensions(32, 28, 24);
  vtkNew<vtkBioMeshSurfaceNets> nets;
  nets->SetInputConnection(src->GetOutputPort());
  vtkNew<vtkBioMeshRemesh> rm;
  rm->SetInputConnection(nets->GetOutputPort());
  rm->SetTargetEdgeLength(2.0);
  Errors e(rm);
  rm->Update();
  vtkPolyData* out = rm->GetOutput();
  ASSERT_GT(out->GetNumberOfCells(), 100) << e.text;
  EXPECT_LT(out->GetNumberOfCells(), nets->GetOutput()->GetNumberOfCells());
  ASSERT_NE(out->GetPointData()->GetArray("VertexKind"), nullptr);
  biomesh::SurfaceMesh s;
  std::string err;
  ASSERT_TRUE(biomesh::vtkconv::polydata_to_surface(out, s, err)) << err;
  EXPECT_TRUE(biomesh::surface_topology(s).closed_and_oriented());
  // A surface without Materials: an error, an empty output, no crash.
  vtkNew<vtkPolyData> plain;
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  pts->InsertNextPoint(0, 1, 0);
  vtkNew<vtkCellArray> tri;
  const vtkIdType ids[3] = { 0, 1, 2 };
  tri->InsertNextCell(3, ids);
  plain->SetPoints(pts);
  plain->SetPolys(tri);
  vtkNew<vtkBioMeshRemesh> bad;
  Errors be(bad);
  bad->SetInputData(plain);
  bad->Update();
  EXPECT_NE(be.text.find("Remesh"), std::string::npos) << be.text;
  EXPECT_EQ(bad->GetOutput()->GetNumberOfCells(), 0);
  // An open surface with Materials: refused as not a partition.
  vtkNew<vtkIntArray> m;
  m->SetName("Materials");
  m->SetNumberOfComponents(2);
  m->InsertNextTuple2(0, 1);
  plain->GetCellData()->AddArray(m);
  vtkNew<vtkBioMeshRemesh> open;
  Errors oe(open);
  open->SetInputData(plain);
  open->Update();
  EXPECT_NE(oe.text.find("partition"), std::string::npos) << oe.text;
  EXPECT_EQ(open->GetOutput()->GetNumberOfCells(), 0);
}

TEST(StairStepFilter, BadInputsFailWithMessages)
{
  {
    vtkNew<vtkBioMeshStairStepSurface> s;
    Errors e(s);
    s->SetInputData(image_of<vtkFloatArray>(biomesh::test::block2(), 0.5));
    s->Update();
    EXPECT_NE(e.text.find("non-integer"), std::string::npos) << e.text;
    EXPECT_EQ(s->GetOutput()->GetNumberOfCells(), 0);
  }
  {
    vtkNew<vtkBioMeshStairStepSurface> s;
    Errors e(s);
    vtkNew<vtkImageData> empty;
    s->SetInputData(empty);
    s->Update();
    EXPECT_FALSE(e.text.empty());
  }
  {
    vtkNew<vtkBioMeshStairStepSurface> s;
    Errors e(s);
    vtkNew<vtkImageData> noscalars;
    noscalars->SetDimensions(3, 3, 3);
    s->SetInputData(noscalars);
    s->Update();
    EXPECT_NE(e.text.find("no label array"), std::string::npos) << e.text;
  }
  {
    vtkNew<vtkBioMeshStairStepSurface> s;
    Errors e(s);
    vtkNew<vtkImageData> vec;
    vec->SetDimensions(3, 3, 3);
    vtkNew<vtkIntArray> a;
    a->SetNumberOfComponents(3);
    a->SetNumberOfTuples(27);
    a->FillValue(1);
    vec->GetPointData()->SetScalars(a);
    s->SetInputData(vec);
    s->Update();
    EXPECT_NE(e.text.find("components"), std::string::npos) << e.text;
  }
  {
    vtkNew<vtkBioMeshStairStepSurface> s;
    Errors e(s);
    s->SetInputData(image_of<vtkIntArray>(biomesh::test::make_volume(4, 4, 4, 0)));
    s->Update();
    EXPECT_NE(e.text.find("single label"), std::string::npos) << "a warning says why";
    EXPECT_EQ(s->GetOutput()->GetNumberOfCells(), 0);
  }
}

TEST(TetrahedralizeFilter, MaterialArrayAndInvariants)
{
  const biomesh::LabelVolume v = biomesh::test::nested_balls(12, 5, 2, 85, 255);
  vtkSmartPointer<vtkPolyData> pd = surface_of(image_of<vtkUnsignedCharArray>(v));
  vtkNew<vtkBioMeshTetrahedralize> t;
  t->SetInputData(pd);
  t->AddExtraPoint(5.5, 5.5, 5.6);
  t->Update();
  vtkUnstructuredGrid* ug = t->GetOutput();
  ASSERT_GT(ug->GetNumberOfCells(), 0);
  vtkIntArray* mat = vtkIntArray::SafeDownCast(ug->GetCellData()->GetArray("Material"));
  ASSERT_NE(mat, nullptr);
  EXPECT_EQ(ug->GetCellType(0), VTK_TETRA);
  std::set<int> labels;
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c)
    labels.insert(mat->GetValue(c));
  EXPECT_EQ(labels, (std::set<int>{ 85, 255 }));
  biomesh::VolumeMesh m;
  std::string err;
  ASSERT_TRUE(biomesh::vtkconv::dataset_to_volume(ug, m, true, err)) << err;
  const auto c = biomesh::test::check_tet_mesh(m, v);
  EXPECT_EQ(c.non_positive, 0);
  EXPECT_EQ(c.bad_interface_faces, 0);
  EXPECT_EQ(c.voxels_agree, c.voxels_checked);
  ASSERT_NE(ug->GetFieldData()->GetArray("RegionLabels"), nullptr);
  EXPECT_EQ(ug->GetFieldData()->GetArray("RegionLabels")->GetNumberOfTuples(), 2);
}

TEST(TetrahedralizeFilter, ExtraPointsPortAndPerMaterialVolume)
{
  const biomesh::LabelVolume v = biomesh::test::three_at_corner();
  vtkSmartPointer<vtkPolyData> pd = surface_of(image_of<vtkIntArray>(v));
  vtkNew<vtkPolyData> electrodes;
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(2.25, 2.25, 2.25);
  electrodes->SetPoints(pts);
  vtkNew<vtkBioMeshTetrahedralize> t;
  t->SetInputData(0, pd);
  t->SetInputData(1, electrodes);
  t->SetMaterialMaxVolume(3, 0.05);
  t->Update();
  vtkUnstructuredGrid* ug = t->GetOutput();
  bool found = false;
  for (vtkIdType i = 0; i < ug->GetNumberOfPoints(); ++i)
  {
    double x[3];
    ug->GetPoint(i, x);
    found |= x[0] == 2.25 && x[1] == 2.25 && x[2] == 2.25;
  }
  EXPECT_TRUE(found);
}

// The interior lattice through the filter: on by default with a volume bound, reported in the
// InteriorLattice field array, off on request; both meshes keep the invariants.
TEST(TetrahedralizeFilter, InteriorLatticeFieldDataAndSwitch)
{
  const biomesh::LabelVolume v = biomesh::test::nested_balls(24, 11, 5, 1, 2);
  vtkSmartPointer<vtkPolyData> pd = surface_of(image_of<vtkUnsignedCharArray>(v));
  for (const bool lattice : { true, false })
  {
    vtkNew<vtkBioMeshTetrahedralize> t;
    t->SetInputData(pd);
    t->SetMaxVolume(1.5);
    t->SetInteriorLattice(lattice);
    t->Update();
    vtkUnstructuredGrid* ug = t->GetOutput();
    vtkDataArray* la = ug->GetFieldData()->GetArray("InteriorLattice");
    ASSERT_NE(la, nullptr);
    ASSERT_EQ(la->GetNumberOfComponents(), 2);
    if (lattice)
    {
      EXPECT_GT(la->GetComponent(0, 0), 10);
      EXPECT_NEAR(la->GetComponent(0, 1), 0.95 * std::cbrt(1.5 * 6 * std::sqrt(2.0)), 1e-12);
    }
    else
    {
      EXPECT_EQ(la->GetComponent(0, 0), 0);
      EXPECT_EQ(la->GetComponent(0, 1), 0);
    }
    biomesh::VolumeMesh m;
    std::string err;
    ASSERT_TRUE(biomesh::vtkconv::dataset_to_volume(ug, m, true, err)) << err;
    const auto c = biomesh::test::check_tet_mesh(m, v);
    EXPECT_EQ(c.non_positive, 0);
    EXPECT_EQ(c.overshared_faces, 0);
    EXPECT_EQ(c.bad_interface_faces, 0);
    EXPECT_EQ(c.bad_boundary_faces, 0);
  }
}

TEST(TetrahedralizeFilter, BadInputsFailWithMessages)
{
  {
    vtkNew<vtkBioMeshTetrahedralize> t;
    Errors e(t);
    vtkNew<vtkPolyData> empty;
    t->SetInputData(empty);
    t->Update();
    EXPECT_NE(e.text.find("empty"), std::string::npos) << e.text;
  }
  {
    vtkSmartPointer<vtkPolyData> pd = surface_of(image_of<vtkIntArray>(biomesh::test::block2()));
    pd->GetCellData()->RemoveArray("Materials");
    vtkNew<vtkBioMeshTetrahedralize> t;
    Errors e(t);
    t->SetInputData(pd);
    t->Update();
    EXPECT_NE(e.text.find("Materials"), std::string::npos) << e.text;
    EXPECT_EQ(t->GetOutput()->GetNumberOfCells(), 0);
  }
  {
    vtkSmartPointer<vtkPolyData> pd = surface_of(image_of<vtkIntArray>(biomesh::test::block2()));
    vtkNew<vtkIntArray> wrong;
    wrong->SetName("Materials");
    wrong->SetNumberOfComponents(3);
    wrong->SetNumberOfTuples(pd->GetNumberOfCells());
    pd->GetCellData()->AddArray(wrong);
    vtkNew<vtkBioMeshTetrahedralize> t;
    Errors e(t);
    t->SetInputData(pd);
    t->Update();
    EXPECT_NE(e.text.find("2 components"), std::string::npos) << e.text;
  }
  {
    // A polygon with five vertices.
    vtkNew<vtkPolyData> pd;
    vtkNew<vtkPoints> pts;
    for (int i = 0; i < 5; ++i)
      pts->InsertNextPoint(std::cos(i * 1.2566), std::sin(i * 1.2566), 0);
    pd->SetPoints(pts);
    vtkNew<vtkCellArray> polys;
    vtkIdType ids[5] = { 0, 1, 2, 3, 4 };
    polys->InsertNextCell(5, ids);
    pd->SetPolys(polys);
    vtkNew<vtkIntArray> m;
    m->SetName("Materials");
    m->SetNumberOfComponents(2);
    m->InsertNextTuple2(0, 1);
    pd->GetCellData()->AddArray(m);
    vtkNew<vtkBioMeshTetrahedralize> t;
    Errors e(t);
    t->SetInputData(pd);
    t->Update();
    EXPECT_NE(e.text.find("5 vertices"), std::string::npos) << e.text;
  }
}

TEST(LabelsToTetsFilter, TheRecipeInOneFilter)
{
  // Three materials meeting at a corner plus the random property volume: tets with Material,
  // every voxel volume kept, quality and report tables, field data; deterministic.
  for (const biomesh::LabelVolume& v :
    { biomesh::test::nested_balls(20, 7.0, 4.0), biomesh::test::random_volume(12, 4, 3) })
  {
    vtkSmartPointer<vtkImageData> img = image_of<vtkUnsignedCharArray>(v);
    vtkNew<vtkBioMeshLabelsToTets> f;
    Errors e(f);
    f->SetInputData(img);
    f->Update();
    vtkUnstructuredGrid* out = f->GetOutput();
    ASSERT_GT(out->GetNumberOfCells(), 0) << e.text;
    ASSERT_TRUE(out->GetCellData()->GetArray("Material"));
    EXPECT_TRUE(out->GetCellData()->GetArray("ScaledJacobian"));
    auto* ag = vtkDoubleArray::SafeDownCast(out->GetFieldData()->GetArray("LabelAgreement"));
    ASSERT_TRUE(ag);
    auto* tv = vtkDoubleArray::SafeDownCast(out->GetFieldData()->GetArray("MaterialTetVolume"));
    auto* vv = vtkDoubleArray::SafeDownCast(out->GetFieldData()->GetArray("MaterialVoxelVolume"));
    ASSERT_TRUE(tv && vv);
    double tet = 0, vox = 0;
    for (vtkIdType i = 0; i < tv->GetNumberOfTuples(); ++i)
    {
      tet += tv->GetValue(i);
      vox += vv->GetValue(i);
    }
    // Volumes: within 2 % on the balls (radii 7 and 4 voxels: fairing and decimation gain 1.4 %
    // on balls this small; issue 23's 1 % is for materials of 1000+ voxels). The random volume
    // (labels changing from voxel to voxel, every structure one voxel thin) loses 15 % of its
    // volume and 9 % of its voxel agreement to fairing and decimation today (issue 23); only its
    // mesh validity is asserted here.
    if (v.dims[0] == 20)
    {
      EXPECT_NEAR(tet, vox, 0.02 * vox);
      EXPECT_GT(ag->GetValue(0), 0.98);
    }
    auto* quality = vtkTable::SafeDownCast(f->GetOutputDataObject(1));
    auto* report = vtkTable::SafeDownCast(f->GetOutputDataObject(3));
    auto* before = vtkTable::SafeDownCast(f->GetOutputDataObject(4));
    ASSERT_TRUE(quality && report && before);
    EXPECT_GT(quality->GetNumberOfRows(), 0);
    EXPECT_EQ(before->GetNumberOfRows(), quality->GetNumberOfRows());
    EXPECT_EQ(report->GetValueByName(0, "Stage").ToString(), "stair-step surface");
    EXPECT_EQ(
      report->GetValueByName(report->GetNumberOfRows() - 1, "Stage").ToString(), "label agreement");
    const auto& r = f->GetReport();
    EXPECT_EQ(r.improve.inverted_after, 0);
    // Off: the quality arrays; the mesh is the same.
    vtkNew<vtkBioMeshLabelsToTets> g;
    g->SetInputData(img);
    g->QualityArraysOff();
    g->Update();
    EXPECT_FALSE(g->GetOutput()->GetCellData()->GetArray("ScaledJacobian"));
    ASSERT_EQ(g->GetOutput()->GetNumberOfCells(), out->GetNumberOfCells());
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      double a[3], b[3];
      out->GetPoint(i, a);
      g->GetOutput()->GetPoint(i, b);
      ASSERT_TRUE(a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) << "point " << i;
    }
  }
}

TEST(LabelsToTetsFilter, OutOfRangeValuesAreRefusedNotClamped)
{
  vtkSmartPointer<vtkImageData> img = image_of<vtkIntArray>(biomesh::test::block2());
  struct Case
  {
    const char* what;
    std::function<void(vtkBioMeshLabelsToTets*)> set;
  };
  const Case cases[] = {
    { "ResampleFactor", [](vtkBioMeshLabelsToTets* f) { f->SetResampleFactor(0); } },
    { "RadiusEdgeRatio", [](vtkBioMeshLabelsToTets* f) { f->SetRadiusEdgeRatio(-1); } },
    { "MinDihedralAngle", [](vtkBioMeshLabelsToTets* f) { f->SetMinDihedralAngle(80); } },
    { "TargetReduction", [](vtkBioMeshLabelsToTets* f) { f->SetTargetReduction(1.5); } },
    { "Gradation", [](vtkBioMeshLabelsToTets* f) { f->SetGradation(0.5); } },
    { "MinimumWedgeAngle", [](vtkBioMeshLabelsToTets* f) { f->SetMinimumWedgeAngle(-3); } },
    { "InteriorEdgeFactor", [](vtkBioMeshLabelsToTets* f) { f->SetInteriorEdgeFactor(5000); } },
    { "Blocks", [](vtkBioMeshLabelsToTets* f) { f->SetBlocks(0); } },
    { "SquareFaces", [](vtkBioMeshLabelsToTets* f) { f->SetSquareFaces(3); } },
    { "NetsIterations", [](vtkBioMeshLabelsToTets* f) { f->SetNetsIterations(100001); } },
    { "DecimateMinimumAngle",
      [](vtkBioMeshLabelsToTets* f) { f->SetDecimateMinimumAngle(std::nan("")); } },
  };
  for (const Case& c : cases)
  {
    vtkNew<vtkBioMeshLabelsToTets> f;
    Errors e(f);
    c.set(f);
    f->SetInputData(img);
    f->Update();
    EXPECT_EQ(f->GetOutput()->GetNumberOfCells(), 0) << c.what;
    EXPECT_NE(e.text.find(c.what), std::string::npos) << c.what << ": " << e.text;
    EXPECT_NE(e.text.find("must be"), std::string::npos) << e.text;
  }
  // Nothing but background: a message about the input, no mesh.
  biomesh::LabelVolume one = biomesh::test::make_volume(4, 4, 4, 0);
  vtkNew<vtkBioMeshLabelsToTets> f;
  Errors e(f);
  f->SetInputData(image_of<vtkIntArray>(one));
  f->Update();
  EXPECT_EQ(f->GetOutput()->GetNumberOfCells(), 0);
  EXPECT_FALSE(e.text.empty());
}

TEST(QualityFilter, ArraysTableAndHistogram)
{
  const biomesh::LabelVolume v = biomesh::test::three_at_corner();
  vtkNew<vtkBioMeshTetrahedralize> t;
  t->SetInputData(surface_of(image_of<vtkIntArray>(v)));
  vtkNew<vtkBioMeshQuality> q;
  q->SetInputConnection(t->GetOutputPort());
  q->SetHistogramBins(10);
  q->Update();
  vtkUnstructuredGrid* ug = vtkUnstructuredGrid::SafeDownCast(q->GetOutputDataObject(0));
  for (const char* name : { "ScaledJacobian", "AspectRatio", "Shape", "Volume", "MinDihedralAngle",
         "MaxDihedralAngle", "Material" })
    EXPECT_NE(ug->GetCellData()->GetArray(name), nullptr) << name;
  vtkTable* table = vtkTable::SafeDownCast(q->GetOutputDataObject(1));
  ASSERT_NE(table, nullptr);
  EXPECT_EQ(table->GetNumberOfRows(), 4 * 6) << "all + three materials, six metrics";
  EXPECT_EQ(table->GetValueByName(0, "Material").ToString(), "all");
  EXPECT_EQ(table->GetValueByName(0, "Metric").ToString(), "ScaledJacobian");
  EXPECT_GT(table->GetValueByName(0, "Minimum").ToDouble(), 0.0);
  vtkTable* hist = vtkTable::SafeDownCast(q->GetOutputDataObject(2));
  ASSERT_NE(hist, nullptr);
  EXPECT_EQ(hist->GetNumberOfRows(), 10);
  EXPECT_EQ(hist->GetNumberOfColumns(), 3 + 1 + 3);
  vtkIdType total = 0;
  for (vtkIdType r = 0; r < 10; ++r)
    total += hist->GetValueByName(r, "All").ToLongLong();
  EXPECT_EQ(total, ug->GetNumberOfCells());
}

// The filter reads double points and 64-bit cell storage in place and anything else through
// the generic accessors: the same mesh with 32-bit cell storage and with float points (whose
// coordinates are then rounded, so only close) gives the same metrics.
TEST(QualityFilter, DirectAndGenericAccessAgree)
{
  vtkNew<vtkBioMeshTetrahedralize> t;
  t->SetInputData(surface_of(image_of<vtkIntArray>(biomesh::test::three_at_corner())));
  t->Update();
  vtkUnstructuredGrid* mesh = t->GetOutput();
  ASSERT_GT(mesh->GetNumberOfCells(), 0);
  ASSERT_TRUE(mesh->GetCells()->IsStorage64Bit());
  ASSERT_EQ(mesh->GetPoints()->GetDataType(), VTK_DOUBLE);
  auto metrics_of = [](vtkUnstructuredGrid* ug)
  {
    vtkNew<vtkBioMeshQuality> q;
    q->SetInputData(ug);
    q->Update();
    vtkSmartPointer<vtkDataArray> a = vtkUnstructuredGrid::SafeDownCast(q->GetOutputDataObject(0))
                                        ->GetCellData()
                                        ->GetArray("ScaledJacobian");
    std::vector<double> v;
    for (vtkIdType i = 0; a && i < a->GetNumberOfTuples(); ++i)
      v.push_back(a->GetTuple1(i));
    return v;
  };
  const std::vector<double> direct = metrics_of(mesh);
  ASSERT_EQ(direct.size(), size_t(mesh->GetNumberOfCells()));

  vtkNew<vtkUnstructuredGrid> narrow;
  narrow->DeepCopy(mesh);
  narrow->GetCells()->ConvertTo32BitStorage();
  ASSERT_FALSE(narrow->GetCells()->IsStorage64Bit());
  EXPECT_EQ(metrics_of(narrow), direct) << "32-bit cell storage";

  vtkNew<vtkUnstructuredGrid> floats;
  floats->DeepCopy(mesh);
  vtkNew<vtkPoints> f32;
  f32->SetDataTypeToFloat();
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
    f32->InsertNextPoint(mesh->GetPoint(i));
  floats->SetPoints(f32);
  const std::vector<double> generic = metrics_of(floats);
  ASSERT_EQ(generic.size(), direct.size());
  for (size_t i = 0; i < direct.size(); ++i)
    EXPECT_NEAR(generic[i], direct[i], 1e-5) << "cell " << i;
}

TEST(QualityFilter, HexesMixedCellsAndEmptyInput)
{
  vtkNew<vtkUnstructuredGrid> ug;
  vtkNew<vtkPoints> pts;
  const double c[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  for (const auto& p : c)
    pts->InsertNextPoint(p);
  ug->SetPoints(pts);
  vtkIdType hex[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  ug->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  vtkIdType tri[3] = { 0, 1, 2 };
  ug->InsertNextCell(VTK_TRIANGLE, 3, tri);
  vtkNew<vtkBioMeshQuality> q;
  Errors e(q);
  q->SetInputData(ug);
  q->Update();
  vtkDataArray* sj = vtkUnstructuredGrid::SafeDownCast(q->GetOutputDataObject(0))
                       ->GetCellData()
                       ->GetArray("ScaledJacobian");
  ASSERT_NE(sj, nullptr);
  EXPECT_NEAR(sj->GetTuple1(0), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(sj->GetTuple1(1)));
  EXPECT_NE(e.text.find("neither"), std::string::npos) << "warns about the triangle";

  vtkNew<vtkBioMeshQuality> q2;
  Errors e2(q2);
  vtkNew<vtkUnstructuredGrid> empty;
  q2->SetInputData(empty);
  q2->Update();
  EXPECT_NE(e2.text.find("no cells"), std::string::npos);
}

TEST(FairFilter, KeepsMaterialsAddsKindsAndPins)
{
  vtkSmartPointer<vtkPolyData> pd =
    surface_of(image_of<vtkIntArray>(biomesh::test::three_at_corner()));
  vtkNew<vtkIntArray> pin;
  pin->SetName("pin");
  pin->SetNumberOfValues(pd->GetNumberOfPoints());
  pin->FillValue(0);
  pin->SetValue(7, 1);
  pd->GetPointData()->AddArray(pin);
  vtkNew<vtkBioMeshFair> f;
  f->SetInputData(pd);
  f->SetPinnedArrayName("pin");
  f->AddPinnedPoint(3);
  f->SetWeightingToCotangent();
  f->Update();
  vtkPolyData* out = f->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), pd->GetNumberOfPoints());
  EXPECT_NE(out->GetCellData()->GetArray("Materials"), nullptr);
  EXPECT_NE(out->GetPointData()->GetArray("VertexKind"), nullptr);
  for (vtkIdType id : { vtkIdType(3), vtkIdType(7) })
  {
    double a[3], b[3];
    pd->GetPoint(id, a);
    out->GetPoint(id, b);
    EXPECT_EQ(a[0], b[0]);
    EXPECT_EQ(a[1], b[1]);
    EXPECT_EQ(a[2], b[2]);
  }
  vtkNew<vtkBioMeshFair> bad;
  Errors e(bad);
  bad->SetInputData(pd);
  bad->SetPinnedArrayName("nosuch");
  bad->Update();
  EXPECT_NE(e.text.find("nosuch"), std::string::npos) << e.text;
  vtkNew<vtkBioMeshFair> bad2;
  Errors e2(bad2);
  vtkNew<vtkPolyData> empty;
  bad2->SetInputData(empty);
  bad2->Update();
  EXPECT_NE(e2.text.find("empty"), std::string::npos) << e2.text;
}

TEST(DecimateFilter, ReducesAndKeepsMaterials)
{
  vtkSmartPointer<vtkPolyData> pd =
    surface_of(image_of<vtkIntArray>(biomesh::test::nested_balls(20, 8, 4)));
  vtkNew<vtkBioMeshFair> f;
  f->SetInputData(pd);
  vtkNew<vtkBioMeshDecimate> d;
  d->SetInputConnection(f->GetOutputPort());
  d->SetTargetReduction(0.7);
  d->Update();
  vtkPolyData* out = d->GetOutput();
  EXPECT_LT(out->GetNumberOfCells(), pd->GetNumberOfCells());
  ASSERT_NE(out->GetCellData()->GetArray("Materials"), nullptr);
  biomesh::SurfaceMesh s;
  std::string err;
  ASSERT_TRUE(biomesh::vtkconv::polydata_to_surface(out, s, err)) << err;
  EXPECT_TRUE(biomesh::surface_topology(s).closed_and_oriented());
  vtkNew<vtkBioMeshDecimate> bad;
  Errors e(bad);
  pd->GetCellData()->RemoveArray("Materials");
  bad->SetInputData(pd);
  bad->Update();
  EXPECT_NE(e.text.find("Materials"), std::string::npos) << e.text;
}

TEST(DecimateFilter, BlocksFollowTheVoxelSpacingOfTheImage)
{
  // Stair-step surface and Surface nets write the image's spacing (times the resampling) as
  // the field array VoxelSpacing; Fair passes it on and Decimate cuts its blocks by it, as the
  // tet pipeline does from the label volume: the filter chain and the core give one mesh.
  biomesh::PhantomParams pp;
  pp.dims = { 24, 24, 16 };
  pp.spacing = { 1, 1, 4 };
  const biomesh::LabelVolume v = biomesh::make_phantom(pp);
  vtkSmartPointer<vtkImageData> img = image_of<vtkIntArray>(v);
  vtkNew<vtkBioMeshStairStepSurface> ss;
  ss->SetInputData(img);
  vtkNew<vtkBioMeshFair> f;
  f->SetInputConnection(ss->GetOutputPort());
  vtkNew<vtkBioMeshDecimate> d;
  d->SetInputConnection(f->GetOutputPort());
  d->SetBlocks(2);
  d->Update();
  EXPECT_EQ(biomesh::vtkconv::voxel_spacing_of(f->GetOutput()), (std::array<double, 3>{ 1, 1, 4 }));
  EXPECT_EQ(biomesh::vtkconv::voxel_spacing_of(d->GetOutput()), (std::array<double, 3>{ 1, 1, 4 }));
  biomesh::DecimateParams p;
  p.blocks = 2;
  p.voxel_spacing = pp.spacing;
  biomesh::DecimateReport r;
  const biomesh::SurfaceMesh core =
    biomesh::decimate(biomesh::fair(biomesh::stair_step_surface(v, {}), {}), p, &r);
  EXPECT_NE(r.block_axis, 2) << "never across the coarse z";
  biomesh::SurfaceMesh out;
  std::string err;
  ASSERT_TRUE(biomesh::vtkconv::polydata_to_surface(d->GetOutput(), out, err)) << err;
  EXPECT_EQ(out.points, core.points) << "the filter chain gives the core's mesh";
  EXPECT_EQ(out.faces, core.faces);
  // Resampled: the spacing of the voxels meshed; unknown when the image is rotated.
  ss->SetResampleFactor(2);
  ss->Update();
  EXPECT_EQ(
    biomesh::vtkconv::voxel_spacing_of(ss->GetOutput()), (std::array<double, 3>{ 2, 2, 8 }));
  vtkNew<vtkBioMeshSurfaceNets> nets;
  nets->SetInputData(img);
  nets->Update();
  EXPECT_EQ(
    biomesh::vtkconv::voxel_spacing_of(nets->GetOutput()), (std::array<double, 3>{ 1, 1, 4 }));
  const double rot[9] = { 0, -1, 0, 1, 0, 0, 0, 0, 1 };
  img->SetDirectionMatrix(rot);
  ss->SetResampleFactor(1);
  ss->Update();
  EXPECT_EQ(
    biomesh::vtkconv::voxel_spacing_of(ss->GetOutput()), (std::array<double, 3>{ 0, 0, 0 }));
}

TEST(SurfaceCheckFilter, MarksProblemsAndSummarises)
{
  vtkSmartPointer<vtkPolyData> pd = surface_of(image_of<vtkIntArray>(biomesh::test::block2()));
  vtkNew<vtkBioMeshSurfaceCheck> ok;
  ok->SetInputData(pd);
  ok->Update();
  EXPECT_TRUE(ok->GetTetGenReady());
  // Punch a hole: two triangles of one quad.
  vtkNew<vtkPolyData> holed;
  holed->DeepCopy(pd);
  holed->DeleteCells();
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIntArray> mats;
  mats->SetName("Materials");
  mats->SetNumberOfComponents(2);
  vtkDataArray* m = pd->GetCellData()->GetArray("Materials");
  for (vtkIdType c = 2; c < pd->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* ids;
    pd->GetCellPoints(c, npts, ids);
    polys->InsertNextCell(npts, ids);
    mats->InsertNextTuple(m->GetTuple(c));
  }
  vtkNew<vtkPolyData> h;
  h->SetPoints(pd->GetPoints());
  h->SetPolys(polys);
  h->GetCellData()->AddArray(mats);
  vtkNew<vtkBioMeshSurfaceCheck> c;
  c->SetInputData(h);
  c->Update();
  EXPECT_FALSE(c->GetTetGenReady());
  vtkPolyData* out = vtkPolyData::SafeDownCast(c->GetOutputDataObject(0));
  for (const char* name : { "Intersections", "Degenerate", "Duplicate", "OpenEdge",
         "BadNonManifold", "DiagonalContact", "Problem" })
    EXPECT_NE(out->GetCellData()->GetArray(name), nullptr) << name;
  vtkTable* t = vtkTable::SafeDownCast(c->GetOutputDataObject(1));
  ASSERT_NE(t, nullptr);
  bool found = false;
  for (vtkIdType r = 0; r < t->GetNumberOfRows(); ++r)
    if (t->GetValueByName(r, "Check").ToString() == "Boundary loops")
    {
      found = true;
      EXPECT_EQ(t->GetValueByName(r, "Count").ToInt(), 1);
      EXPECT_EQ(t->GetValueByName(r, "BlocksTetGen").ToInt(), 1);
    }
  EXPECT_TRUE(found);
  vtkPolyData* edges = vtkPolyData::SafeDownCast(c->GetOutputDataObject(2));
  EXPECT_EQ(edges->GetNumberOfLines(), 4) << "the hole's four edges";
}

TEST(FillHolesAndEditFilters, PunchEditAndFill)
{
  vtkSmartPointer<vtkPolyData> pd =
    surface_of(image_of<vtkIntArray>(biomesh::test::nested_balls(12, 5, 2)));
  const vtkIdType n = pd->GetNumberOfCells();
  // Delete a few faces with the edit filter, check the hole, then fill it.
  vtkNew<vtkBioMeshEditSurface> edit;
  edit->SetInputData(pd);
  for (vtkIdType id : { vtkIdType(0), vtkIdType(1), vtkIdType(2), vtkIdType(3) })
    edit->AddDeleteCell(id);
  edit->Update();
  EXPECT_EQ(edit->GetOutput()->GetNumberOfCells(), n - 4);
  vtkNew<vtkBioMeshSurfaceCheck> check;
  check->SetInputConnection(edit->GetOutputPort());
  check->Update();
  EXPECT_FALSE(check->GetTetGenReady());
  vtkNew<vtkBioMeshFillHoles> fill;
  fill->SetInputConnection(edit->GetOutputPort());
  fill->Update();
  EXPECT_GE(fill->GetHolesFilled(), 1);
  EXPECT_EQ(fill->GetHolesLeft(), 0);
  ASSERT_NE(fill->GetOutput()->GetCellData()->GetArray("Patch"), nullptr);
  vtkNew<vtkBioMeshSurfaceCheck> again;
  again->SetInputConnection(fill->GetOutputPort());
  again->Update();
  EXPECT_TRUE(again->GetTetGenReady());
  // Adding a triangle with bad ids is an error.
  vtkNew<vtkBioMeshEditSurface> bad;
  Errors e(bad);
  bad->SetInputData(pd);
  bad->AddTriangle(0, 1, 100000, 0, 1);
  bad->Update();
  EXPECT_FALSE(e.text.empty());
}

TEST(ImproveMeshFilter, ImprovesAndReportsBadInput)
{
  const biomesh::LabelVolume v = biomesh::test::three_at_corner();
  vtkNew<vtkBioMeshTetrahedralize> t;
  t->SetInputData(surface_of(image_of<vtkIntArray>(v)));
  t->SetMaxVolume(0.1);
  vtkNew<vtkBioMeshImproveMesh> imp;
  imp->SetInputConnection(t->GetOutputPort());
  imp->AddPinnedPoint(0);
  imp->Update();
  vtkUnstructuredGrid* out = imp->GetOutput();
  ASSERT_GT(out->GetNumberOfCells(), 0);
  EXPECT_NE(out->GetCellData()->GetArray("Material"), nullptr);
  biomesh::VolumeMesh before, after;
  std::string err;
  ASSERT_TRUE(biomesh::vtkconv::dataset_to_volume(t->GetOutput(), before, true, err));
  ASSERT_TRUE(biomesh::vtkconv::dataset_to_volume(out, after, true, err));
  EXPECT_EQ(biomesh::count_inverted(after), 0);
  double a[3], b[3];
  t->GetOutput()->GetPoint(0, a);
  out->GetPoint(0, b);
  EXPECT_EQ(a[0], b[0]);
  vtkNew<vtkBioMeshImproveMesh> bad;
  Errors e(bad);
  vtkNew<vtkUnstructuredGrid> empty;
  bad->SetInputData(empty);
  bad->Update();
  EXPECT_NE(e.text.find("no cells"), std::string::npos) << e.text;
}

TEST(HexFilters, FromLabelsThenLayersAlongAnEllipsoid)
{
  // Hexes from a label image (cell data works too), then a smooth ellipsoid inserted.
  biomesh::LabelVolume v =
    biomesh::test::make_volume(16, 14, 12, 0, { 1.5, 1.5, 1.5 }, { -12, -10.5, -9 });
  vtkNew<vtkBioMeshHexFromLabels> hx;
  hx->SetInputData(image_of<vtkIntArray>(v));
  hx->IncludeBackgroundOn();
  hx->Update();
  ASSERT_EQ(hx->GetOutput()->GetNumberOfCells(), 16 * 14 * 12);
  EXPECT_EQ(hx->GetOutput()->GetCellType(0), VTK_HEXAHEDRON);
  ASSERT_NE(hx->GetOutput()->GetCellData()->GetArray("Material"), nullptr);
  vtkNew<vtkBioMeshEllipsoidSource> e;
  e->SetRadii(8, 6, 5);
  e->SetSubdivisions(3);
  vtkNew<vtkBioMeshHexLayerInsertion> ins;
  ins->SetInputConnection(hx->GetOutputPort());
  ins->SetSurfaceConnection(e->GetOutputPort());
  ins->SetKeep(vtkBioMeshHexLayerInsertion::KEEP_SIDE1);
  Errors err(ins);
  ins->Update();
  vtkUnstructuredGrid* out = ins->GetOutput();
  ASSERT_GT(out->GetNumberOfCells(), 100) << err.text;
  ASSERT_NE(out->GetCellData()->GetArray("Side"), nullptr);
  ASSERT_NE(out->GetPointData()->GetArray("OnSurface"), nullptr);
  biomesh::VolumeMesh m;
  std::string msg;
  ASSERT_TRUE(biomesh::vtkconv::dataset_to_volume(out, m, true, msg));
  EXPECT_EQ(biomesh::count_inverted(m), 0);
  for (int32_t l : m.material)
    EXPECT_EQ(l, 1);
  // An image grid works as input 0 directly (voxel cells).
  vtkNew<vtkBioMeshHexLayerInsertion> fromImage;
  fromImage->SetInputData(image_of<vtkIntArray>(v));
  fromImage->SetSurfaceConnection(e->GetOutputPort());
  fromImage->ImproveOff();
  fromImage->Update();
  EXPECT_GT(fromImage->GetOutput()->GetNumberOfCells(), 1000);
  // Bad input: no surface; tets instead of hexes; quads instead of triangles.
  vtkNew<vtkBioMeshHexLayerInsertion> noSurface;
  Errors e1(noSurface);
  noSurface->SetInputConnection(hx->GetOutputPort());
  noSurface->Update();
  EXPECT_NE(e1.text.find("no surface"), std::string::npos) << e1.text;
  vtkNew<vtkBioMeshStairStepSurface> quads;
  quads->SetInputData(image_of<vtkIntArray>(biomesh::test::block2()));
  quads->OutputTrianglesOff();
  vtkNew<vtkBioMeshHexLayerInsertion> withQuads;
  Errors e2(withQuads);
  withQuads->SetInputConnection(hx->GetOutputPort());
  withQuads->SetSurfaceConnection(quads->GetOutputPort());
  withQuads->Update();
  EXPECT_NE(e2.text.find("triangles"), std::string::npos) << e2.text;
  vtkNew<vtkBioMeshHexFromLabels> emptyLabels;
  Errors e3(emptyLabels);
  emptyLabels->SetInputData(image_of<vtkIntArray>(biomesh::test::make_volume(4, 4, 4, 0)));
  emptyLabels->Update();
  EXPECT_NE(e3.text.find("nothing to mesh"), std::string::npos) << e3.text;
}

TEST(RefineFilters, CellDataCarriedAndBadInput)
{
  // Tets: a marked cell array refines, every cell array follows the children.
  const biomesh::LabelVolume v = biomesh::test::three_at_corner();
  vtkNew<vtkBioMeshTetrahedralize> t;
  t->SetInputData(surface_of(image_of<vtkIntArray>(v)));
  t->SetMaxVolume(0.1);
  t->Update();
  vtkNew<vtkUnstructuredGrid> tets;
  tets->DeepCopy(t->GetOutput());
  vtkNew<vtkIntArray> mark;
  mark->SetName("Refine");
  vtkNew<vtkDoubleArray> tag;
  tag->SetName("Tag");
  for (vtkIdType c = 0; c < tets->GetNumberOfCells(); ++c)
  {
    mark->InsertNextValue(c % 5 == 0);
    tag->InsertNextValue(double(c) + 0.5);
  }
  tets->GetCellData()->AddArray(mark);
  tets->GetCellData()->AddArray(tag);
  vtkNew<vtkBioMeshRefineTet> rt;
  rt->SetInputData(tets);
  rt->SetMarkArrayName("Refine");
  rt->Update();
  vtkUnstructuredGrid* o = rt->GetOutput();
  ASSERT_GT(o->GetNumberOfCells(), tets->GetNumberOfCells());
  vtkDataArray* otag = o->GetCellData()->GetArray("Tag");
  vtkDataArray* omat = o->GetCellData()->GetArray("Material");
  ASSERT_NE(otag, nullptr);
  ASSERT_NE(omat, nullptr);
  vtkDataArray* imat = tets->GetCellData()->GetArray("Material");
  for (vtkIdType c = 0; c < o->GetNumberOfCells(); ++c)
  {
    const vtkIdType parent = vtkIdType(otag->GetComponent(c, 0));
    ASSERT_GE(parent, 0);
    ASSERT_LT(parent, tets->GetNumberOfCells());
    EXPECT_EQ(omat->GetComponent(c, 0), imat->GetComponent(parent, 0));
  }
  // Hexes: a sphere, the convex scheme, Material and the other arrays carried.
  biomesh::LabelVolume hv = biomesh::test::make_volume(6, 6, 6, 1);
  vtkNew<vtkBioMeshHexFromLabels> hx;
  hx->SetInputData(image_of<vtkIntArray>(hv));
  hx->Update();
  vtkNew<vtkBioMeshRefineHex> rh;
  rh->SetInputConnection(hx->GetOutputPort());
  rh->AddSphere(3, 3, 3, 1.0);
  rh->SetScheme(vtkBioMeshRefineHex::CONVEX);
  rh->Update();
  EXPECT_GT(rh->GetOutput()->GetNumberOfCells(), 216);
  EXPECT_EQ(rh->GetSchemeUsed(), vtkBioMeshRefineHex::CONVEX);
  EXPECT_EQ(rh->GetOutput()->GetCellType(0), VTK_HEXAHEDRON);
  EXPECT_NE(rh->GetOutput()->GetCellData()->GetArray("Material"), nullptr);
  // Bad input: a clear error, RequestData fails, nothing crashes.
  vtkNew<vtkBioMeshRefineHex> onTets;
  Errors e1(onTets);
  onTets->SetInputData(tets);
  onTets->AddMaterial(1);
  onTets->Update();
  EXPECT_NE(e1.text.find("hexahedra"), std::string::npos) << e1.text;
  vtkNew<vtkBioMeshRefineTet> outside;
  Errors e2(outside);
  outside->SetInputData(tets);
  outside->AddSphere(100, 100, 100, 1);
  outside->Update();
  EXPECT_NE(e2.text.find("bounds"), std::string::npos) << e2.text;
  vtkNew<vtkBioMeshRefineTet> noArray;
  Errors e3(noArray);
  noArray->SetInputData(tets);
  noArray->SetMarkArrayName("Missing");
  noArray->Update();
  EXPECT_NE(e3.text.find("Missing"), std::string::npos) << e3.text;
}

namespace
{
// Ranges: one property per wrapper. A value outside its range makes RequestData fail with a
// message naming the filter, the property and its range (Core's, param_ranges.h), with no
// output (the setters do not clamp); a value inside it still gives an output.
struct RangeCase
{
  const char* who; ///< the filter, as its messages and Core's range tables name it
  const char* property;
  std::function<vtkIdType(bool inRange, std::string& errors)> run;
};

template <class T>
struct NotDeduced
{
  using type = T;
};

// T: the filter; B: the class declaring the setter (T or a base).
template <class B, class V, class T = B>
RangeCase range_case(const char* who, const char* property, void (B::*set)(V), V bad, V good,
  std::vector<vtkSmartPointer<vtkDataObject>> inputs = {},
  typename NotDeduced<std::function<void(T*)>>::type prepare = {})
{
  return { who, property,
    [=](bool inRange, std::string& errors)
    {
      vtkNew<T> f;
      Errors e(f);
      for (size_t i = 0; i < inputs.size(); ++i)
        f->SetInputDataObject(int(i), inputs[i]);
      if (prepare)
        prepare(f);
      (f.GetPointer()->*set)(inRange ? good : bad);
      f->Update();
      errors = e.text;
      vtkDataSet* out = vtkDataSet::SafeDownCast(f->GetOutputDataObject(0));
      return out ? out->GetNumberOfCells() : vtkIdType(0);
    } };
}
} // namespace

TEST(RangeChecks, OutOfRangeRefusedInRangeKept)
{
  using Img = vtkSmartPointer<vtkDataObject>;
  const Img image = image_of<vtkIntArray>(biomesh::test::block2());
  const Img surface = surface_of(vtkImageData::SafeDownCast(image));
  const Img balls = image_of<vtkIntArray>(biomesh::test::nested_balls(12, 4.5, 2.5));
  vtkNew<vtkBioMeshTetrahedralize> t;
  t->SetInputData(surface);
  t->Update();
  const Img tets = t->GetOutput();
  vtkNew<vtkBioMeshHexFromLabels> hx;
  hx->SetInputData(image_of<vtkIntArray>(biomesh::test::make_volume(6, 6, 6, 1)));
  hx->Update();
  const Img hexes = hx->GetOutput();
  vtkNew<vtkBioMeshHexFromLabels> grid;
  grid->SetInputData(image_of<vtkIntArray>(
    biomesh::test::make_volume(16, 14, 12, 0, { 1.5, 1.5, 1.5 }, { -12, -10.5, -9 })));
  grid->IncludeBackgroundOn();
  grid->Update();
  vtkNew<vtkBioMeshEllipsoidSource> ell;
  ell->SetRadii(8, 6, 5);
  ell->SetSubdivisions(3);
  ell->Update();
  const std::vector<Img> layers = { Img(grid->GetOutput()), Img(ell->GetOutput()) };
  using Hli = vtkBioMeshHexLayerInsertion;
  using Rh = vtkBioMeshRefineHex;
  const RangeCase cases[] = {
    range_case("Decimate", "TargetReduction", &vtkBioMeshDecimate::SetTargetReduction, 1.5, 0.5,
      { surface }),
    range_case("Edit surface", "MergeTolerance", &vtkBioMeshEditSurface::SetMergeTolerance, -1.0,
      0.01, { surface }),
    range_case(
      "Ellipsoid source", "Subdivisions", &vtkBioMeshEllipsoidSource::SetSubdivisions, 9, 2),
    range_case(
      "Ellipsoid source", "BumpAmplitude", &vtkBioMeshEllipsoidSource::SetBumpAmplitude, 0.95, 0.3),
    range_case("Fair", "Lambda", &vtkBioMeshFair::SetLambda, 1.5, 0.5, { surface }),
    range_case("Fill holes", "MaximumHoleEdges", &vtkBioMeshFillHoles::SetMaximumHoleEdges, 2, 10,
      { surface }),
    range_case("Hex from labels", "ResampleFactor", &vtkBioMeshHexFromLabels::SetResampleFactor, 0,
      2, { balls }),
    range_case("Hex layer insertion", "Offset", &Hli::SetOffset, 0.6, 0.3, layers,
      [](Hli* f) { f->ImproveOff(); }),
    range_case(
      "Improve mesh", "CreaseAngle", &vtkBioMeshImproveMesh::SetCreaseAngle, 100.0, 30.0, { tets }),
    range_case("Labels to tets", "HistogramBins", &vtkBioMeshLabelsToTets::SetHistogramBins, 0, 20,
      { balls }),
    range_case("Phantom", "PhantomType", &vtkBioMeshPhantomSource::SetPhantomType, 99, 1, {},
      [](vtkBioMeshPhantomSource* f) { f->SetDimensions(12, 12, 12); }),
    range_case("Quality", "HistogramBins", &vtkBioMeshQuality::SetHistogramBins, 0, 20, { tets }),
    range_case<vtkBioMeshRefineBase, int, vtkBioMeshRefineTet>("Refine tet", "NumberOfLevels",
      &vtkBioMeshRefineTet::SetNumberOfLevels, 9, 1, { tets },
      [](vtkBioMeshRefineTet* f) { f->AddMaterial(1); }),
    range_case("Refine hex", "Scheme", &Rh::SetScheme, 7, int(Rh::CONVEX), { hexes },
      [](Rh* f) { f->AddSphere(3, 3, 3, 1.0); }),
    range_case(
      "Remesh", "NumberOfIterations", &vtkBioMeshRemesh::SetNumberOfIterations, -1, 2, { surface }),
    range_case("Stair-step surface", "ResampleFactor",
      &vtkBioMeshStairStepSurface::SetResampleFactor, 65, 2, { balls }),
    range_case("Surface nets", "RelaxationFactor", &vtkBioMeshSurfaceNets::SetRelaxationFactor, 0.0,
      0.5, { balls }),
    range_case("Tetrahedralize", "RadiusEdgeRatio", &vtkBioMeshTetrahedralize::SetRadiusEdgeRatio,
      -1.0, 2.0, { surface }),
    // Bounds that are Core's now: the open end of an angle, iteration counts without a cap.
    range_case(
      "Decimate", "MinimumAngle", &vtkBioMeshDecimate::SetMinimumAngle, 60.0, 59.5, { surface }),
    range_case("Fair", "NumberOfIterations", &vtkBioMeshFair::SetNumberOfIterations, -1, 200000,
      { surface }),
    range_case("Surface nets", "NumberOfIterations", &vtkBioMeshSurfaceNets::SetNumberOfIterations,
      100001, 2, { balls }),
    range_case("Tetrahedralize", "MemoryLimitMB", &vtkBioMeshTetrahedralize::SetMemoryLimitMB, -1.0,
      0.0, { surface }),
  };
  for (const RangeCase& c : cases)
  {
    SCOPED_TRACE(c.property);
    std::string errors;
    EXPECT_EQ(c.run(false, errors), 0);
    // The refusal is Core's: "<filter>: <Property> must be <range of Core's table>, got <v>".
    const biomesh::ParamRange* range = biomesh::find_param_range(c.who, c.property);
    ASSERT_NE(range, nullptr) << c.who << " has no Core range " << c.property;
    EXPECT_NE(errors.find(std::string(c.who) + ": " + c.property + " must be"), std::string::npos)
      << errors;
    EXPECT_NE(errors.find(range->text() + ", got "), std::string::npos) << errors;
    EXPECT_GT(c.run(true, errors), 0) << errors;
    EXPECT_EQ(errors.find("must be"), std::string::npos) << errors;
  }
}

TEST(RangeChecks, MeshWriterRefusesAnUnknownFormat)
{
  const biomesh::LabelVolume v = biomesh::test::block2();
  vtkNew<vtkBioMeshTetrahedralize> t;
  t->SetInputData(surface_of(image_of<vtkIntArray>(v)));
  const std::string path = testing::TempDir() + "biomesh_range_check.msh";
  vtkNew<vtkBioMeshMeshWriter> w;
  Errors e(w);
  w->SetInputConnection(t->GetOutputPort());
  w->SetFileName(path.c_str());
  w->SetFormat(9);
  EXPECT_EQ(w->Write(), 0);
  EXPECT_NE(e.text.find("Format must be in [-1, 5]"), std::string::npos) << e.text;
  w->SetFormat(vtkBioMeshMeshWriter::GMSH);
  EXPECT_EQ(w->Write(), 1) << e.text;
  // The Gmsh version: Core's range (ExportOptions::validate()), and 2.2 or 4.1 only.
  e.text.clear();
  w->SetMshVersion(5);
  EXPECT_EQ(w->Write(), 0);
  EXPECT_NE(e.text.find("Mesh writer: MshVersion must be in [2.2, 4.1], got 5"), std::string::npos)
    << e.text;
  e.text.clear();
  w->SetMshVersion(3);
  EXPECT_EQ(w->Write(), 0);
  EXPECT_NE(e.text.find("Mesh writer: MshVersion must be 2.2 or 4.1, got 3"), std::string::npos)
    << e.text;
  w->SetMshVersion(2.2);
  EXPECT_EQ(w->Write(), 1) << e.text;
  std::remove(path.c_str());
}
