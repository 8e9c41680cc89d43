/**
 * @class   vtkBioMeshPhantomSource
 * @brief   Synthetic segmented label volumes for tests, demos and benchmarks.
 *
 * Produces a vtkImageData with a point array "Labels" (unsigned char, voxel centres at the
 * points). Types:
 * - NestedSpheres: background 0 and three concentric spheres, labels 1 (outer), 2, 3 (core).
 * - Torso: air 0, soft tissue 1, two lungs 2 (one label, two components), a heart 3 touching
 *   both lungs (lung-heart-tissue triple curves), spine bone 4, blood pool 5 inside the heart.
 * - Liver: organ 1, a bent vessel 2 through it, and a handful of stray single voxels 3.
 * - Balls: two overlapping balls 2 and 3 sharing an interface disc, inside a ball 1.
 * Shapes scale with the volume's extent, so any resolution and (anisotropic) spacing works.
 *
 * @sa biomesh::make_phantom
 */
#ifndef vtkBioMeshPhantomSource_h
#define vtkBioMeshPhantomSource_h

#include "BioMesh3DFiltersModule.h"
#include <vtkImageAlgorithm.h>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshPhantomSource : public vtkImageAlgorithm
{
public:
  static vtkBioMeshPhantomSource* New();
  vtkTypeMacro(vtkBioMeshPhantomSource, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum PhantomTypes
  {
    NESTED_SPHERES = 0,
    TORSO = 1,
    LIVER = 2,
    BALLS = 3,
    THIN = 4,
    CONTACTS = 5,
    JUNCTIONS = 6,
    RANDOM = 7,
    RANDOM_FINE = 8,
    THORAX = 9,
    HEAD = 10
  };

  ///@{
  /// Which phantom (default TORSO).
  vtkSetMacro(PhantomType, int);
  vtkGetMacro(PhantomType, int);
  void SetPhantomTypeToNestedSpheres() { this->SetPhantomType(NESTED_SPHERES); }
  void SetPhantomTypeToTorso() { this->SetPhantomType(TORSO); }
  void SetPhantomTypeToLiver() { this->SetPhantomType(LIVER); }
  void SetPhantomTypeToBalls() { this->SetPhantomType(BALLS); }
  void SetPhantomTypeToThorax() { this->SetPhantomType(THORAX); }
  void SetPhantomTypeToHead() { this->SetPhantomType(HEAD); }
  ///@}

  ///@{
  /// Voxels per axis (default 64 64 64).
  vtkSetVector3Macro(Dimensions, int);
  vtkGetVector3Macro(Dimensions, int);
  ///@}

  ///@{
  /// Voxel size per axis (default 1 1 1).
  vtkSetVector3Macro(Spacing, double);
  vtkGetVector3Macro(Spacing, double);
  ///@}

  ///@{
  /// Centre of voxel (0,0,0) (default 0 0 0).
  vtkSetVector3Macro(Origin, double);
  vtkGetVector3Macro(Origin, double);
  ///@}

  ///@{
  /// Seed for random parts (the Liver phantom's stray voxels), default 1.
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);
  ///@}

protected:
  vtkBioMeshPhantomSource();
  ~vtkBioMeshPhantomSource() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int PhantomType = TORSO;
  int Dimensions[3] = { 64, 64, 64 };
  double Spacing[3] = { 1, 1, 1 };
  double Origin[3] = { 0, 0, 0 };
  int Seed = 1;

private:
  vtkBioMeshPhantomSource(const vtkBioMeshPhantomSource&) = delete;
  void operator=(const vtkBioMeshPhantomSource&) = delete;
};

#endif
