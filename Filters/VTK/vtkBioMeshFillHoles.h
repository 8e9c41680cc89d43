/**
 * @class   vtkBioMeshFillHoles
 * @brief   Fills holes of a multi-material surface with fair patches (Liepa 2003).
 *
 * Every boundary loop (edges where a material's boundary is open) up to MaximumHoleEdges is
 * closed by the minimum-weight triangulation of Liepa ("Filling holes in meshes", SGP 2003:
 * flattest first, then smallest area), refined to the density around it and faired (thin
 * plate, only the new points move). Patches take the material pair of the faces around the
 * hole (the majority pair when they differ). Output cell array `Patch` marks the new faces.
 * @sa biomesh::fill_holes, vtkBioMeshSurfaceCheck
 */
#ifndef vtkBioMeshFillHoles_h
#define vtkBioMeshFillHoles_h

#include "BioMesh3DFiltersModule.h"
#include <vtkPolyDataAlgorithm.h>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshFillHoles : public vtkPolyDataAlgorithm
{
public:
  static vtkBioMeshFillHoles* New();
  vtkTypeMacro(vtkBioMeshFillHoles, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Largest hole (boundary edges) to fill (default 500).
  vtkSetMacro(MaximumHoleEdges, int);
  vtkGetMacro(MaximumHoleEdges, int);
  ///@}

  ///@{
  /// Refine patches to the surrounding density (default on).
  vtkSetMacro(Refine, bool);
  vtkGetMacro(Refine, bool);
  vtkBooleanMacro(Refine, bool);
  ///@}

  ///@{
  /// Fair the new points (default on).
  vtkSetMacro(FairPatch, bool);
  vtkGetMacro(FairPatch, bool);
  vtkBooleanMacro(FairPatch, bool);
  ///@}

  /// Holes filled in the last run.
  vtkGetMacro(HolesFilled, int);
  /// Holes left open in the last run (too large, not closed, rejected).
  vtkGetMacro(HolesLeft, int);

protected:
  vtkBioMeshFillHoles() = default;
  ~vtkBioMeshFillHoles() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int MaximumHoleEdges = 500;
  bool Refine = true;
  bool FairPatch = true;
  int HolesFilled = 0;
  int HolesLeft = 0;

private:
  vtkBioMeshFillHoles(const vtkBioMeshFillHoles&) = delete;
  void operator=(const vtkBioMeshFillHoles&) = delete;
};

#endif
