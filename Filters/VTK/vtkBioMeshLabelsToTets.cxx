#include "vtkBioMeshLabelsToTets.h"

#include "tet_pipeline.h"
#include "vtkBioMeshConvert.h"
#include "vtkBioMeshQuality.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkUnstructuredGrid.h>

#include <map>
#include <sstream>

namespace
{
// The seam pass across pieces (MPI ranks). Piece k holds block k, improved with its seam nodes
// held. For each cut plane the upper piece sends the lower one its tets within two rings of the
// plane's seam nodes; the lower piece improves them together with its own such tets as one mesh
// (node positions only: no flips or insertions, so every tet stays in its piece and no node is
// created), with every node that a tet outside the two bands uses, or that lies on another
// plane, held; and sends the upper piece its nodes' new positions. Both pieces then hold the
// same positions for the shared nodes. Planes between pieces k-1 and k run in two rounds (k odd,
// then k even), so that no piece takes part in two planes at once.
const int kSeamTag = 86400;

// One piece's band of tets along a plane as it travels: the nodes' keys (the merged id, or minus
// one more than the piece's own node id), whether each must stay, their positions, the tets (4
// indices into the nodes) and their materials. The message order is the one place it is set.
struct BandMessage
{
  std::vector<vtkIdType> keys, held, cells, mats;
  std::vector<double> xyz;
  vtkIdType nodes() const { return vtkIdType(keys.size()); }
  vtkIdType tets() const { return vtkIdType(mats.size()); }
  void resize(vtkIdType nn, vtkIdType nc)
  {
    keys.resize(size_t(nn));
    held.resize(size_t(nn));
    xyz.resize(size_t(3 * nn));
    cells.resize(size_t(4 * nc));
    mats.resize(size_t(nc));
  }
  // The parts after the header, in message order: (data, count, tag offset).
  template <class F>
  void each_part(F&& f)
  {
    f(keys.data(), nodes(), 1);
    f(held.data(), nodes(), 2);
    f(xyz.data(), 3 * nodes(), 3);
    f(cells.data(), 4 * tets(), 4);
    f(mats.data(), tets(), 5);
  }
  void send(vtkMultiProcessController* ctrl, int to)
  {
    const vtkIdType header[2] = { nodes(), tets() };
    ctrl->Send(header, 2, to, kSeamTag);
    each_part(
      [&](auto* data, vtkIdType n, int k)
      {
        if (n > 0)
          ctrl->Send(data, n, to, kSeamTag + k);
      });
  }
  void receive(vtkMultiProcessController* ctrl, int from)
  {
    vtkIdType header[2] = { 0, 0 };
    ctrl->Receive(header, 2, from, kSeamTag);
    resize(header[0], header[1]);
    each_part(
      [&](auto* data, vtkIdType n, int k)
      {
        if (n > 0)
          ctrl->Receive(data, n, from, kSeamTag + k);
      });
  }
};

void seam_pass(vtkMultiProcessController* ctrl, biomesh::VolumeMesh& mesh,
  const biomesh::TetPipelineReport& rep, int piece, int blocks)
{
  const biomesh::BlockTetReport& br = rep.blocks;
  const int64_t np = mesh.point_count();
  std::vector<int64_t> lower, upper;
  std::vector<char> lowerMask(size_t(np), 0), upperMask(size_t(np), 0), pinned(size_t(np), 0);
  for (size_t i = 0; i < br.seam_nodes.size() && i < br.seam_neighbours.size(); ++i)
  {
    const int64_t v = br.seam_nodes[i];
    if (br.seam_neighbours[i] < piece)
    {
      lower.push_back(v);
      lowerMask[size_t(v)] = 1;
    }
    else
    {
      upper.push_back(v);
      upperMask[size_t(v)] = 1;
    }
  }
  for (const int64_t v : rep.improve_params.pinned)
    if (v >= 0 && v < np && !lowerMask[size_t(v)] && !upperMask[size_t(v)])
      pinned[size_t(v)] = 1;
  auto key = [&](int64_t v) -> vtkIdType
  {
    return size_t(v) < br.merged_ids.size() && br.merged_ids[size_t(v)] >= 0
             ? vtkIdType(br.merged_ids[size_t(v)])
             : -vtkIdType(v + 1);
  };
  biomesh::ImproveParams ip = rep.improve_params;
  ip.topological = false;
  ip.cells.clear();
  ip.materials.clear();
  for (int round = 0; round < 2; ++round)
  {
    const int parity = round == 0 ? 1 : 0;
    if (piece >= 1 && piece < blocks && piece % 2 == parity)
    {
      // The upper piece of the plane below it.
      std::vector<char> also(size_t(np), 0);
      for (int64_t v = 0; v < np; ++v)
        also[size_t(v)] = upperMask[size_t(v)] || pinned[size_t(v)];
      const biomesh::MeshBand band = biomesh::seam_band(mesh, lower, also);
      const vtkIdType nn = vtkIdType(band.nodes.size()), nc = vtkIdType(band.cells.size());
      std::vector<vtkIdType> index(static_cast<size_t>(np), -1);
      BandMessage msg;
      msg.resize(nn, nc);
      for (vtkIdType i = 0; i < nn; ++i)
      {
        const int64_t v = band.nodes[size_t(i)];
        index[size_t(v)] = i;
        msg.keys[size_t(i)] = key(v);
        msg.held[size_t(i)] = band.held[size_t(i)];
        for (int a = 0; a < 3; ++a)
          msg.xyz[size_t(3 * i + a)] = mesh.points[size_t(3 * v + a)];
      }
      for (vtkIdType c = 0; c < nc; ++c)
      {
        for (int k = 0; k < 4; ++k)
          msg.cells[size_t(4 * c + k)] =
            index[size_t(mesh.cells[size_t(4 * band.cells[size_t(c)] + k)])];
        msg.mats[size_t(c)] = mesh.material[size_t(band.cells[size_t(c)])];
      }
      const int to = piece - 1;
      msg.send(ctrl, to);
      if (nn > 0)
      {
        ctrl->Receive(msg.xyz.data(), 3 * nn, to, kSeamTag + 6);
        for (vtkIdType i = 0; i < nn; ++i)
          for (int a = 0; a < 3; ++a)
            mesh.points[size_t(3 * band.nodes[size_t(i)] + a)] = msg.xyz[size_t(3 * i + a)];
      }
    }
    if (piece + 1 < blocks && (piece + 1) % 2 == parity)
    {
      // The lower piece of the plane above it: both bands as one mesh.
      const int from = piece + 1;
      BandMessage msg;
      msg.receive(ctrl, from);
      const vtkIdType nn = msg.nodes(), nc = msg.tets();
      std::vector<char> also(size_t(np), 0);
      for (int64_t v = 0; v < np; ++v)
        also[size_t(v)] = lowerMask[size_t(v)] || pinned[size_t(v)];
      const biomesh::MeshBand band = biomesh::seam_band(mesh, upper, also);
      biomesh::VolumeMesh part;
      std::vector<char> partHeld;
      std::map<vtkIdType, int64_t> shared; // key >= 0 -> part node
      std::vector<int64_t> index(static_cast<size_t>(np), -1);
      for (size_t i = 0; i < band.nodes.size(); ++i)
      {
        const int64_t v = band.nodes[i];
        index[size_t(v)] = int64_t(i);
        part.points.insert(
          part.points.end(), mesh.points.begin() + 3 * v, mesh.points.begin() + 3 * v + 3);
        partHeld.push_back(band.held[i]);
        if (key(v) >= 0)
          shared[key(v)] = int64_t(i);
      }
      std::vector<int64_t> theirs(static_cast<size_t>(nn));
      for (vtkIdType i = 0; i < nn; ++i)
      {
        const auto it = msg.keys[size_t(i)] >= 0 ? shared.find(msg.keys[size_t(i)]) : shared.end();
        if (it != shared.end())
        {
          theirs[size_t(i)] = it->second;
          partHeld[size_t(it->second)] = partHeld[size_t(it->second)] || msg.held[size_t(i)];
        }
        else
        {
          theirs[size_t(i)] = part.point_count();
          part.points.insert(
            part.points.end(), msg.xyz.begin() + 3 * i, msg.xyz.begin() + 3 * i + 3);
          partHeld.push_back(char(msg.held[size_t(i)] != 0));
        }
      }
      for (const int64_t c : band.cells)
      {
        for (int k = 0; k < 4; ++k)
          part.cells.push_back(index[size_t(mesh.cells[size_t(4 * c + k)])]);
        part.material.push_back(mesh.material[size_t(c)]);
      }
      for (vtkIdType c = 0; c < nc; ++c)
      {
        for (int k = 0; k < 4; ++k)
          part.cells.push_back(theirs[size_t(msg.cells[size_t(4 * c + k)])]);
        part.material.push_back(int32_t(msg.mats[size_t(c)]));
      }
      biomesh::ImproveParams pp = ip;
      pp.pinned.clear();
      for (size_t i = 0; i < partHeld.size(); ++i)
        if (partHeld[i])
          pp.pinned.push_back(int64_t(i));
      try
      {
        if (part.cell_count() > 0 && pp.pinned.size() < size_t(part.point_count()))
          part = biomesh::improve_mesh(part, pp);
      }
      catch (const std::exception& e)
      {
        vtkGenericWarningMacro("Labels to tets: the seam pass between blocks "
                               << from << " and " << from + 1
                               << " left the seam as it was: " << e.what());
      }
      for (size_t i = 0; i < band.nodes.size(); ++i)
        for (int a = 0; a < 3; ++a)
          mesh.points[size_t(3 * band.nodes[i] + a)] = part.points[3 * i + size_t(a)];
      for (vtkIdType i = 0; i < nn; ++i)
        for (int a = 0; a < 3; ++a)
          msg.xyz[size_t(3 * i + a)] = part.points[size_t(3 * theirs[size_t(i)] + a)];
      if (nn > 0)
        ctrl->Send(msg.xyz.data(), 3 * nn, from, kSeamTag + 6);
    }
  }
}
} // namespace

vtkStandardNewMacro(vtkBioMeshLabelsToTets);

vtkBioMeshLabelsToTets::vtkBioMeshLabelsToTets()
  : Report(new biomesh::TetPipelineReport)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(5);
  // Every default comes from the recipe's one home, biomesh::TetPipelineParams.
  this->SetParams(biomesh::TetPipelineParams());
  this->QualityArrays = true;
  this->HistogramBins = 20;
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkBioMeshLabelsToTets::~vtkBioMeshLabelsToTets() = default;

void vtkBioMeshLabelsToTets::AddKeepLabel(int label)
{
  this->KeepLabels.push_back(label);
  this->Modified();
}

void vtkBioMeshLabelsToTets::RemoveAllKeepLabels()
{
  this->KeepLabels.clear();
  this->Modified();
}

void vtkBioMeshLabelsToTets::AddExtraPoint(double x, double y, double z)
{
  this->ExtraPoints.insert(this->ExtraPoints.end(), { x, y, z });
  this->Modified();
}

void vtkBioMeshLabelsToTets::RemoveAllExtraPoints()
{
  this->ExtraPoints.clear();
  this->Modified();
}

void vtkBioMeshLabelsToTets::AddElectrode(double x, double y, double z, double radius, double size)
{
  this->Electrodes.insert(this->Electrodes.end(), { x, y, z, radius, size });
  this->Modified();
}

void vtkBioMeshLabelsToTets::RemoveAllElectrodes()
{
  this->Electrodes.clear();
  this->Modified();
}

void vtkBioMeshLabelsToTets::SetMaterialSize(int label, double size)
{
  this->MaterialSizes[label] = size;
  this->Modified();
}

void vtkBioMeshLabelsToTets::RemoveAllMaterialSizes()
{
  this->MaterialSizes.clear();
  this->Modified();
}

const biomesh::TetPipelineReport& vtkBioMeshLabelsToTets::GetReport() const
{
  return *this->Report;
}

void vtkBioMeshLabelsToTets::SetParams(const biomesh::TetPipelineParams& p)
{
  this->KeepLabels.assign(p.keep.begin(), p.keep.end());
  this->BackgroundLabel = p.background;
  this->ResampleFactor = p.resample;
  this->Extraction = int(p.extraction);
  this->NetsIterations = p.nets_iterations;
  this->SquareFaces = static_cast<int>(p.square_faces);
  this->Fair = int(p.fair);
  this->FairIterations = p.fair_params.iterations;
  this->Remesh = p.remesh;
  this->RemeshEdge = p.remesh_edge;
  this->RemeshMaxEdge = p.remesh_max_edge;
  this->RemeshAdaptivity = p.remesh_adaptivity;
  this->Decimate = int(p.decimate);
  this->TargetReduction = p.decimate_params.target_reduction;
  this->DecimateMinimumAngle = p.decimate_params.min_angle;
  this->DecimateFinishAngle = p.decimate_params.finish_angle;
  this->DecimateBlocks = p.decimate_params.blocks;
  this->DecimateMaximumEdge = p.decimate_params.max_edge;
  this->DecimateThicknessFactor = p.decimate_params.thickness_factor;
  this->MinimumWedgeAngle = p.decimate_params.wedge.material_deg;
  this->RadiusEdgeRatio = p.tet.radius_edge_ratio;
  this->MinDihedralAngle = p.tet.min_dihedral;
  this->MaxVolume = p.tet.max_volume;
  this->KeepBoundary = int(p.keep_boundary);
  this->InteriorEdgeFactor = p.interior_edge_factor;
  this->Blocks = p.blocks;
  this->InteriorLattice = p.tet.interior_lattice;
  this->LatticeSpacing = p.tet.lattice_spacing;
  this->LatticeClearance = p.tet.lattice_clearance;
  this->TimeLimit = p.tet.time_limit;
  this->Gradation = p.tet.gradation;
  this->LabelAgreement = p.agreement;
  this->Improve = p.improve;
  this->ImproveMethod = int(p.improve_params.method);
  this->ImproveIterations = p.improve_params.iterations;
  this->SlideSurfaceNodes = p.improve_params.surface_nodes == biomesh::SurfaceNodes::Slide;
  this->CreaseAngle = p.improve_params.crease_angle;
  this->Envelope = p.envelope;
  this->Fallback = p.fallback;
  this->ExtraPoints = p.tet.extra_points;
  this->Electrodes.clear();
  for (const auto& e : p.tet.electrodes)
    this->Electrodes.insert(this->Electrodes.end(), { e.x, e.y, e.z, e.radius, e.size });
  this->MaterialSizes.clear();
  for (const auto& kv : p.tet.size_per_material)
    this->MaterialSizes[kv.first] = kv.second;
  this->Modified();
}

biomesh::TetPipelineParams vtkBioMeshLabelsToTets::MakeParams() const
{
  biomesh::TetPipelineParams p;
  p.background = this->BackgroundLabel;
  p.keep.assign(this->KeepLabels.begin(), this->KeepLabels.end());
  p.resample = this->ResampleFactor;
  p.extraction = static_cast<biomesh::SurfaceExtraction>(this->Extraction);
  p.nets_iterations = this->NetsIterations;
  p.square_faces = static_cast<biomesh::SquareFaces>(this->SquareFaces);
  p.fair = static_cast<biomesh::Toggle>(this->Fair);
  p.fair_params.iterations = this->FairIterations;
  p.remesh = this->Remesh;
  p.remesh_edge = this->RemeshEdge;
  p.remesh_max_edge = this->RemeshMaxEdge;
  p.remesh_adaptivity = this->RemeshAdaptivity;
  p.decimate = static_cast<biomesh::Toggle>(this->Decimate);
  p.decimate_params.target_reduction = this->TargetReduction;
  p.decimate_params.min_angle = this->DecimateMinimumAngle;
  p.decimate_params.finish_angle = this->DecimateFinishAngle;
  p.decimate_params.blocks = this->DecimateBlocks;
  p.decimate_params.max_edge = this->DecimateMaximumEdge;
  p.decimate_params.thickness_factor = this->DecimateThicknessFactor;
  p.fair_params.wedge.material_deg = this->MinimumWedgeAngle;
  p.decimate_params.wedge.material_deg = this->MinimumWedgeAngle;
  p.tet.radius_edge_ratio = this->RadiusEdgeRatio;
  p.tet.min_dihedral = this->MinDihedralAngle;
  p.tet.max_volume = this->MaxVolume;
  p.keep_boundary = static_cast<biomesh::Toggle>(this->KeepBoundary);
  p.interior_edge_factor = this->InteriorEdgeFactor;
  p.blocks = this->Blocks;
  p.tet.interior_lattice = this->InteriorLattice;
  p.tet.lattice_spacing = this->LatticeSpacing;
  p.tet.lattice_clearance = this->LatticeClearance;
  p.tet.time_limit = this->TimeLimit;
  p.tet.extra_points = this->ExtraPoints;
  for (size_t e = 0; e + 4 < this->Electrodes.size(); e += 5)
    p.tet.electrodes.push_back({ this->Electrodes[e], this->Electrodes[e + 1],
      this->Electrodes[e + 2], this->Electrodes[e + 3], this->Electrodes[e + 4] });
  for (const auto& kv : this->MaterialSizes)
    p.tet.size_per_material[kv.first] = kv.second;
  p.tet.gradation = this->Gradation;
  p.agreement = this->LabelAgreement;
  p.improve = this->Improve;
  p.improve_params.method = static_cast<biomesh::ImproveMethod>(this->ImproveMethod);
  p.improve_params.iterations = this->ImproveIterations;
  p.improve_params.surface_nodes =
    this->SlideSurfaceNodes ? biomesh::SurfaceNodes::Slide : biomesh::SurfaceNodes::Fixed;
  p.improve_params.crease_angle = this->CreaseAngle;
  p.envelope = this->Envelope;
  p.fallback = this->Fallback;
  return p;
}

int vtkBioMeshLabelsToTets::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkBioMeshLabelsToTets::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkUnstructuredGrid" : "vtkTable");
  return 1;
}

int vtkBioMeshLabelsToTets::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  outputVector->GetInformationObject(0)->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

int vtkBioMeshLabelsToTets::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Every piece cuts its block from the whole volume (and the surface stages run on all of it).
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  if (!in)
    return 1;
  using SDDP = vtkStreamingDemandDrivenPipeline;
  if (in->Has(SDDP::WHOLE_EXTENT()))
    in->Set(SDDP::UPDATE_EXTENT(), in->Get(SDDP::WHOLE_EXTENT()), 6);
  in->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
  in->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
  in->Set(SDDP::EXACT_EXTENT(), 1);
  return 1;
}

int vtkBioMeshLabelsToTets::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  *this->Report = biomesh::TetPipelineReport();
  biomesh::TetPipelineParams p = this->MakeParams();
  // Pieces: piece k of n meshes block k of n blocks; the pieces' ids agree where they meet.
  using SDDP = vtkStreamingDemandDrivenPipeline;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int piece =
    outInfo->Has(SDDP::UPDATE_PIECE_NUMBER()) ? outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()) : 0;
  const int pieces = outInfo->Has(SDDP::UPDATE_NUMBER_OF_PIECES())
                       ? outInfo->Get(SDDP::UPDATE_NUMBER_OF_PIECES())
                       : 1;
  vtkMultiProcessController* ctrl = vtkMultiProcessController::GetGlobalController();
  const bool collective = pieces > 1 && ctrl && ctrl->GetNumberOfProcesses() == pieces &&
                          ctrl->GetLocalProcessId() == piece;
  if (pieces > 1)
  {
    p.blocks = std::min(pieces, 64);
    p.only_block = piece < 64 ? piece : 64;
  }
  if (!biomesh::vtkconv::params_valid(this, p) ||
      !biomesh::vtkconv::value_valid(
        this, "Labels to tets", biomesh::kHistogramBins, this->HistogramBins))
    return 0;
  vtkImageData* image = vtkImageData::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  vtkTable* quality = vtkTable::GetData(outputVector, 1);
  vtkTable* histogram = vtkTable::GetData(outputVector, 2);
  vtkTable* report = vtkTable::GetData(outputVector, 3);
  vtkTable* before = vtkTable::GetData(outputVector, 4);
  if (!image)
  {
    vtkErrorMacro("Labels to tets: the input is not an image");
    return 0;
  }
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* array = this->GetInputArrayToProcess(0, inputVector, association);
  array = biomesh::vtkconv::label_array(image, array, association);
  const bool cellData = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  biomesh::vtkconv::image_direction(image, p.direction);
  const biomesh::StageFn onStage = [this](const biomesh::PipelineStage& s)
  {
    std::ostringstream line;
    for (const auto& c : s.counts)
      line << " " << c.first << " " << c.second;
    vtkLog(INFO, "labels to tets: " << s.name << " " << s.seconds << " s" << line.str());
    if (this->OnStage)
      this->OnStage(s.name, s.seconds, s.counts);
  };
  biomesh::VolumeMesh mesh;
  std::string error;
  bool failed = false;
  try
  {
    if (!biomesh::vtkconv::with_label_view(
          image, array, cellData,
          [&](const auto& view)
          {
            mesh = biomesh::mesh_labels(
              view, p, this->Report.get(), onStage, biomesh::vtkconv::progress_of(this, 0.0, 0.95));
          },
          error))
    {
      vtkErrorMacro("Labels to tets: " << error);
      failed = true;
    }
  }
  catch (const std::exception& e)
  {
    // (TetGen's errors in a block name the block and its slices already.)
    const std::string what = e.what();
    const bool named = what.compare(0, 6, "block ") == 0;
    vtkErrorMacro(
      "Labels to tets: " << (pieces > 1 && !named ? "block " + std::to_string(piece + 1) + " of " +
                                                      std::to_string(pieces) + ": "
                                                  : std::string())
                         << what);
    failed = true;
  }
  // Pieces number their nodes and cells after each other's: every piece takes part in the
  // exchange, also one that failed (it sends -1), so that none waits for it.
  std::vector<vtkIdType> innerCounts(size_t(pieces), 0), cellCounts(size_t(pieces), 0);
  const biomesh::BlockTetReport& br = this->Report->blocks;
  const bool blockIds = !failed && pieces > 1 && !br.merged_ids.empty();
  vtkIdType inner = 0;
  if (blockIds)
    for (int64_t i = 0; i < mesh.point_count(); ++i)
      inner += size_t(i) >= br.merged_ids.size() || br.merged_ids[size_t(i)] < 0;
  else if (!failed)
    inner = vtkIdType(mesh.point_count());
  if (collective)
  {
    const vtkIdType mine[2] = { failed ? -1 : inner, failed ? -1 : vtkIdType(mesh.cell_count()) };
    std::vector<vtkIdType> all(size_t(2 * pieces), 0);
    ctrl->AllGather(mine, all.data(), 2);
    std::string bad;
    for (int k = 0; k < pieces; ++k)
    {
      innerCounts[size_t(k)] = all[size_t(2 * k)];
      cellCounts[size_t(k)] = all[size_t(2 * k + 1)];
      if (all[size_t(2 * k)] < 0)
        bad += (bad.empty() ? "" : ", ") + std::to_string(k + 1);
    }
    if (!bad.empty())
    {
      if (!failed)
        vtkErrorMacro("Labels to tets: block " << bad << " of " << pieces
                                               << " failed (its process reports why)");
      return 0;
    }
  }
  else if (failed)
    return 0;
  else
  {
    innerCounts[size_t(piece)] = inner;
    cellCounts[size_t(piece)] = vtkIdType(mesh.cell_count());
  }
  // The seams, improved by the pieces on both sides together (positions only: the counts above
  // stay).
  if (collective && blockIds && p.improve && this->Report->partition.blocks() > 1)
    seam_pass(ctrl, mesh, *this->Report, piece, this->Report->partition.blocks());
  for (const std::string& w : this->Report->warnings)
    vtkWarningMacro("Labels to tets: " << w);

  vtkNew<vtkUnstructuredGrid> grid;
  biomesh::vtkconv::volume_to_ugrid(mesh, grid);
  if (pieces > 1)
  {
    // Global ids: the shared surface numbering first, then each piece's inner nodes in piece
    // order (without the other processes, pieces past this one start 2^40 apart).
    vtkIdType innerBase = blockIds ? vtkIdType(br.merged_surface_points) : 0, cellBase = 0;
    for (int k = 0; k < piece; ++k)
    {
      innerBase += collective ? innerCounts[size_t(k)] : (vtkIdType(1) << 40);
      cellBase += collective ? cellCounts[size_t(k)] : (vtkIdType(1) << 40);
    }
    vtkNew<vtkIdTypeArray> pointIds, cellIds;
    pointIds->SetName("GlobalPointIds");
    cellIds->SetName("GlobalCellIds");
    pointIds->SetNumberOfTuples(mesh.point_count());
    vtkIdType next = innerBase;
    for (int64_t i = 0; i < mesh.point_count(); ++i)
    {
      const int64_t m =
        blockIds && size_t(i) < br.merged_ids.size() ? br.merged_ids[size_t(i)] : -1;
      pointIds->SetValue(i, m >= 0 ? vtkIdType(m) : next++);
    }
    cellIds->SetNumberOfTuples(mesh.cell_count());
    for (int64_t c = 0; c < mesh.cell_count(); ++c)
      cellIds->SetValue(c, cellBase + c);
    grid->GetPointData()->SetGlobalIds(pointIds);
    grid->GetCellData()->SetGlobalIds(cellIds);
  }
  // The quality tables (and per-cell metrics) as BioMesh Quality makes them.
  vtkNew<vtkBioMeshQuality> q;
  q->SetInputData(grid);
  q->SetHistogramBins(this->HistogramBins);
  q->Update();
  output->ShallowCopy(this->QualityArrays ? q->GetOutput() : grid.Get());
  if (pieces > 1)
  {
    // The pieces carry no ghost cells, and asking for them again would mesh the block again
    // (ParaView's .pvtu writer asks for a ghost level of 1 after the update): this output is
    // what any ghost level gets.
    output->GetInformation()->Set(vtkDataObject::DATA_NUMBER_OF_GHOST_LEVELS(), 1 << 20);
  }
  quality->ShallowCopy(vtkTable::SafeDownCast(q->GetOutputDataObject(1)));
  histogram->ShallowCopy(vtkTable::SafeDownCast(q->GetOutputDataObject(2)));
  biomesh::vtkconv::quality_table(this->Report->quality_before, before);

  // Field data: agreement, volumes per material, the regions TetGen was given.
  const biomesh::TetPipelineReport& r = *this->Report;
  vtkFieldData* fd = output->GetFieldData();
  if (r.has_agreement)
  {
    vtkNew<vtkDoubleArray> ag;
    ag->SetName("LabelAgreement");
    ag->InsertNextValue(r.agreement.fraction());
    fd->AddArray(ag);
  }
  vtkNew<vtkIntArray> labels;
  labels->SetName("MaterialLabels");
  vtkNew<vtkDoubleArray> tetVolume, voxelVolume;
  tetVolume->SetName("MaterialTetVolume");
  voxelVolume->SetName("MaterialVoxelVolume");
  for (const auto& kv : r.materials)
  {
    labels->InsertNextValue(kv.first);
    tetVolume->InsertNextValue(kv.second.tet_volume);
    voxelVolume->InsertNextValue(kv.second.voxel_volume);
  }
  fd->AddArray(labels);
  fd->AddArray(tetVolume);
  fd->AddArray(voxelVolume);
  vtkNew<vtkIntArray> regions;
  regions->SetName("RegionLabels");
  for (const auto& reg : r.tetrahedralize.regions)
    regions->InsertNextValue(reg.label);
  fd->AddArray(regions);

  // The report: one row per stage.
  vtkNew<vtkStringArray> stage, counts;
  stage->SetName("Stage");
  counts->SetName("Counts");
  vtkNew<vtkDoubleArray> seconds;
  seconds->SetName("Seconds");
  for (const auto& s : r.stages)
  {
    stage->InsertNextValue(s.name);
    seconds->InsertNextValue(s.seconds);
    std::ostringstream c;
    for (const auto& kv : s.counts)
      c << (c.tellp() > 0 ? ", " : "") << kv.first << " " << kv.second;
    counts->InsertNextValue(c.str());
  }
  report->Initialize();
  report->AddColumn(stage);
  report->AddColumn(seconds);
  report->AddColumn(counts);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshLabelsToTets::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "ResampleFactor: " << this->ResampleFactor << "\n";
  os << indent << "Extraction: " << this->Extraction << "\n";
  os << indent << "SquareFaces: " << this->SquareFaces << "\n";
  os << indent << "Fair: " << this->Fair << "\n";
  os << indent << "Decimate: " << this->Decimate << "\n";
  os << indent << "Remesh: " << this->Remesh << "\n";
  os << indent << "KeepBoundary: " << this->KeepBoundary << "\n";
  os << indent << "InteriorEdgeFactor: " << this->InteriorEdgeFactor << "\n";
  os << indent << "Blocks: " << this->Blocks << "\n";
  os << indent << "Improve: " << this->Improve << "\n";
}
