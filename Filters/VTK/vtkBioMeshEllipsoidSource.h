/**
 * @class   vtkBioMeshEllipsoidSource
 * @brief   A closed triangulated ellipsoid, optionally bumpy: synthetic skull and cavity
 *          surfaces for hex layer insertion and surface tests.
 *
 * Output: vtkPolyData of 20 * 4^Subdivisions triangles from a subdivided icosahedron, radius
 * scaled by 1 + BumpAmplitude * sin(f x) sin(f y) sin(f z) on the unit sphere (f =
 * BumpFrequency), with cell array `Materials` = (OutsideLabel, InsideLabel) sorted and
 * oriented by the surface convention (normal from the smaller label into the larger).
 * @sa biomesh::bumpy_ellipsoid, vtkBioMeshHexLayerInsertion
 */
#ifndef vtkBioMeshEllipsoidSource_h
#define vtkBioMeshEllipsoidSource_h

#include "BioMesh3DFiltersModule.h"
#include <vtkPolyDataAlgorithm.h>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshEllipsoidSource : public vtkPolyDataAlgorithm
{
public:
  static vtkBioMeshEllipsoidSource* New();
  vtkTypeMacro(vtkBioMeshEllipsoidSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetVector3Macro(Center, double);
  vtkGetVector3Macro(Center, double);
  vtkSetVector3Macro(Radii, double);
  vtkGetVector3Macro(Radii, double);
  vtkSetMacro(BumpAmplitude, double);
  vtkGetMacro(BumpAmplitude, double);
  vtkSetMacro(BumpFrequency, double);
  vtkGetMacro(BumpFrequency, double);
  vtkSetMacro(Subdivisions, int);
  vtkGetMacro(Subdivisions, int);
  vtkSetMacro(InsideLabel, int);
  vtkGetMacro(InsideLabel, int);
  vtkSetMacro(OutsideLabel, int);
  vtkGetMacro(OutsideLabel, int);

protected:
  vtkBioMeshEllipsoidSource();
  ~vtkBioMeshEllipsoidSource() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Center[3] = { 0, 0, 0 };
  double Radii[3] = { 10, 8, 7 };
  double BumpAmplitude = 0.0;
  double BumpFrequency = 3.0;
  int Subdivisions = 4;
  int InsideLabel = 1;
  int OutsideLabel = 0;

private:
  vtkBioMeshEllipsoidSource(const vtkBioMeshEllipsoidSource&) = delete;
  void operator=(const vtkBioMeshEllipsoidSource&) = delete;
};

#endif
