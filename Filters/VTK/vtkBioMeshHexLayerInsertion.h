/**
 * @class   vtkBioMeshHexLayerInsertion
 * @brief   Conformal hex meshing by layer insertion: two layers of hexes along a triangle
 *          surface, inserted into a hex mesh (Shepherd's pillowing, as in the BioMesh3D paper).
 *
 * Input 0: a hex mesh (vtkUnstructuredGrid of hexahedra or voxels, e.g. from BioMesh Hex From
 * Labels, or a vtkImageData grid), with or without `Material`. Input 1: a closed or open
 * triangle surface (vtkPolyData; `Materials` not needed). Steps: (1) mark every hex the
 * surface cuts (hex edges against nearby triangles from a bucket grid); (2) flood fill the
 * other hexes into groups, side 1 inside a closed surface (winding number, any orientation) or
 * behind an open one, side 2 the rest; (3) give the cut hexes to IntersectedSide, make the
 * quad interface between the sides a manifold, pull the sides apart, project each interface
 * node onto the surface and build two layers of hexes from the interface quads and the
 * projected nodes; (4) untangle and shape-optimise the hexes around the new layers with the
 * new nodes sliding on the surface (nodes on earlier material interfaces stay, so a second
 * surface can be inserted into the result). Output: the conformal hex mesh with cell arrays
 * `Material` (Side1Label / Side2Label, or the input's) and `Side` (1 or 2), point array
 * `OnSurface` (1 for nodes on the surface, 2 for nodes on a neck around a pinch, see below;
 * an input's OnSurface nodes, from an earlier insertion, stay where they are and are marked 1);
 * optionally only one side (Keep).
 * Pinches (non-manifold edges and vertices of a closed surface, e.g. voxels touching along an
 * edge in a stair-step surface): the layers follow the band side united with a tube of half a
 * mean interface edge around each pinch, so the hexes through it keep a width; the surface
 * nodes there lie on the tube, off the surface by at most its radius (GetNeckNodes,
 * GetMaxNeckOffset, GetNeckRadius after an update; biomesh::kHexLayerNeckRadius).
 * Bad input (not hexes, no surface, not triangles, a surface outside the grid or intersecting
 * itself, a grid too coarse for the surface) fails with a message naming the problem.
 * @sa biomesh::insert_hex_layers
 */
#ifndef vtkBioMeshHexLayerInsertion_h
#define vtkBioMeshHexLayerInsertion_h

#include "BioMesh3DFiltersModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

class vtkAlgorithmOutput;
class vtkPolyData;

class BIOMESH3DFILTERS_EXPORT vtkBioMeshHexLayerInsertion : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkBioMeshHexLayerInsertion* New();
  vtkTypeMacro(vtkBioMeshHexLayerInsertion, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The triangle surface (input port 1).
  void SetSurfaceConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetSurfaceData(vtkPolyData* surface);

  enum Keeps
  {
    KEEP_BOTH = 0,
    KEEP_SIDE1 = 1,
    KEEP_SIDE2 = 2
  };

  ///@{
  /// Side (1 = inside / behind, 2 = outside / in front) the cut hexes join (default 1).
  vtkSetMacro(IntersectedSide, int);
  vtkGetMacro(IntersectedSide, int);
  ///@}

  ///@{
  /// Material of side-1 and side-2 hexes and their layers; negative keeps the input's
  /// `Material` (defaults 1 and -1).
  vtkSetMacro(Side1Label, int);
  vtkGetMacro(Side1Label, int);
  vtkSetMacro(Side2Label, int);
  vtkGetMacro(Side2Label, int);
  ///@}

  ///@{
  /// How the input's materials follow the surface: MATERIALS_LABELS (default) sets them from
  /// Side1Label / Side2Label; MATERIALS_REGIONS, for a multi-material grid such as BioMesh Hex
  /// From Labels' output, keeps each material on the side where most of its hexes lie, gives
  /// the hexes on the other side their side's nearest such material, and lets the nodes of
  /// the input's interfaces that the surface replaces move (the others stay)
  /// (biomesh::LayerMaterials).
  enum MaterialModes
  {
    MATERIALS_LABELS = 0,
    MATERIALS_REGIONS = 1
  };
  vtkSetClampMacro(Materials, int, MATERIALS_LABELS, MATERIALS_REGIONS);
  vtkGetMacro(Materials, int);
  void SetMaterialsToLabels() { this->SetMaterials(MATERIALS_LABELS); }
  void SetMaterialsToRegions() { this->SetMaterials(MATERIALS_REGIONS); }
  ///@}

  ///@{
  /// Output both sides (default), only side 1 (e.g. inside a skull) or only side 2.
  vtkSetMacro(Keep, int);
  vtkGetMacro(Keep, int);
  ///@}

  ///@{
  /// Distance of the pulled-apart interface nodes from the surface, as a fraction of the local
  /// hex size (default 0.35).
  vtkSetMacro(Offset, double);
  vtkGetMacro(Offset, double);
  ///@}

  ///@{
  /// Untangle and shape-optimise around the new layers (default on), with this many sweeps
  /// (default 20) over this many rings of hexes around the layers (default 3).
  vtkSetMacro(Improve, vtkTypeBool);
  vtkGetMacro(Improve, vtkTypeBool);
  vtkBooleanMacro(Improve, vtkTypeBool);
  vtkSetMacro(NumberOfIterations, int);
  vtkGetMacro(NumberOfIterations, int);
  vtkSetMacro(Rings, int);
  vtkGetMacro(Rings, int);
  ///@}

  ///@{
  /// Refuse self-intersecting surfaces (default on).
  vtkSetMacro(CheckIntersections, vtkTypeBool);
  vtkGetMacro(CheckIntersections, vtkTypeBool);
  vtkBooleanMacro(CheckIntersections, vtkTypeBool);
  ///@}

  ///@{
  /// After an update: the surface nodes on a neck around a pinch (OnSurface 2), the largest
  /// distance of one from the surface, and the necks' radius (0: the surface has no pinch).
  vtkGetMacro(NeckNodes, vtkIdType);
  vtkGetMacro(MaxNeckOffset, double);
  vtkGetMacro(NeckRadius, double);
  ///@}

protected:
  vtkBioMeshHexLayerInsertion();
  ~vtkBioMeshHexLayerInsertion() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int IntersectedSide = 1;
  int Side1Label = 1;
  int Side2Label = -1;
  int Keep = KEEP_BOTH;
  int Materials = MATERIALS_LABELS;
  double Offset = 0.35;
  vtkTypeBool Improve = 1;
  int NumberOfIterations = 30;
  int Rings = 3;
  vtkTypeBool CheckIntersections = 1;
  vtkIdType NeckNodes = 0;
  double MaxNeckOffset = 0;
  double NeckRadius = 0;

private:
  vtkBioMeshHexLayerInsertion(const vtkBioMeshHexLayerInsertion&) = delete;
  void operator=(const vtkBioMeshHexLayerInsertion&) = delete;
};

#endif
