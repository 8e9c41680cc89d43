<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshLabelsToTets" class="vtkBioMeshLabelsToTets" label="BioMesh Labels To Tets">
      <Documentation short_help="A label image to conforming multi-material tets in one click: the recipe of biomesh3d tet."
                     long_help="Stair-step surface, fairing, decimation, surface check, TetGen, improvement, quality: the same mesh as the command line.">
        The whole default tet recipe in one filter, with the same defaults as `biomesh3d tet` and
        pvpython's biomesh3d.mesh_labels, so all three give the same mesh: the stair-step surface
        of every label (or surface nets), Taubin fairing that keeps junction curves, thin
        structures and every material wedge of at least the minimum wedge angle,
        topology-preserving decimation (or remeshing), the surface check, TetGen with the surface
        kept after decimation and an interior lattice, material volumes and voxel agreement, mesh
        improvement and the Verdict quality tables. Output 0: tets with cell array Material (the
        labels as they are) and per-cell quality; field data LabelAgreement, MaterialLabels,
        MaterialTetVolume, MaterialVoxelVolume, RegionLabels. Output 1: the quality table per
        material. Output 2: the scaled-Jacobian histogram. Output 3: time and counts of every
        stage. Output 4: the quality table before improvement. A value out of range is refused
        with an error naming it. The step-by-step filters remain for inspecting each stage.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>A segmented label volume (NRRD, NIfTI, MetaImage, VTI ...).</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Labels" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array holding the labels (any integer type; floating point only
        when every value is a whole number).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="BackgroundLabel" command="SetBackgroundLabel" number_of_elements="1" default_values="0">
        <Documentation>Label of empty space (not meshed); also assumed outside the image. Default 0.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="KeepLabels" command="AddKeepLabel" clean_command="RemoveAllKeepLabels"
                         repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Labels to keep; every other label merges into the background. Empty
        (default): all labels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ResampleFactor" command="SetResampleFactor" number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1" max="64"/>
        <Documentation>Majority-vote resampling: blocks of F x F x F voxels become one. 1-64, default 1.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="Extraction" command="SetExtraction" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Stair-step"/>
          <Entry value="1" text="Surface nets"/>
        </EnumerationDomain>
        <Documentation>How the surface is taken from the labels: the stair-step voxel faces
        (exact voxel volumes, then faired; default) or constrained surface nets (smooth already,
        not faired unless Fair is on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NetsIterations" command="SetNetsIterations" number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="0" max="100000"/>
        <Documentation>Surface-nets relaxation sweeps, 0-100000. Default 64.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SquareFaces" command="SetSquareFaces" number_of_elements="1" default_values="2" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off"/>
          <Entry value="1" text="On"/>
          <Entry value="2" text="Auto"/>
        </EnumerationDomain>
        <Documentation>Anisotropic voxels: cut each stair-step voxel face into near-square
        pieces, every edge along an axis into round(spacing / smallest spacing) equal parts, so
        that faces along a CT's coarse slice axis are not slivers that decimation cannot coarsen
        within its angle floor (0.7 x 0.7 x 2.5 mm: 15.6 degree triangles). The shape is
        unchanged. Auto (default) cuts when the uncut faces' triangles would have an angle
        below the decimation's finishing angle (22 degrees: a spacing ratio above 2.48); a
        liver CT's 1 : 2.2 voxels (25 degrees) stay whole, where cutting cost thin labels
        volume. On cuts any anisotropic voxels; Off never.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Fair" command="SetFair" number_of_elements="1" default_values="-1">
        <EnumerationDomain name="enum">
          <Entry value="-1" text="Recipe (stair-step surfaces only)"/>
          <Entry value="0" text="Off"/>
          <Entry value="1" text="On"/>
        </EnumerationDomain>
        <Documentation>Taubin fairing. Default: the recipe's choice (fair stair-step surfaces,
        not surface nets).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FairIterations" command="SetFairIterations" number_of_elements="1" default_values="30">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Fairing lambda|mu step pairs. Default 30.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Remesh" command="SetRemesh" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Isotropic remeshing instead of decimation. Default off.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="RemeshEdge" command="SetRemeshEdge" number_of_elements="1" default_values="2">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Remeshing target edge in voxels of the (resampled) grid, in (0, 1000]. Default 2.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RemeshMaxEdge" command="SetRemeshMaxEdge" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Longest remeshed edge in voxels; 0 (default): four times the target.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RemeshAdaptivity" command="SetRemeshAdaptivity" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Curvature adaptivity of the remeshing (a tolerance fraction of the target
        edge, 0-10); 0 (default): uniform.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Decimate" command="SetDecimate" number_of_elements="1" default_values="-1">
        <EnumerationDomain name="enum">
          <Entry value="-1" text="Recipe (unless remeshing)"/>
          <Entry value="0" text="Off"/>
          <Entry value="1" text="On"/>
        </EnumerationDomain>
        <Documentation>Topology-preserving decimation. Default: the recipe's choice (on unless
        remeshing).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TargetReduction" command="SetTargetReduction" number_of_elements="1" default_values="0.9">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Fraction of the triangles the decimation removes, in [0, 1). Default 0.9.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DecimateMinimumAngle" command="SetDecimateMinimumAngle" number_of_elements="1" default_values="15">
        <DoubleRangeDomain name="range" min="0" max="60"/>
        <Documentation>No collapse may make a triangle angle below this (degrees, [0, 60)). Default 15.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DecimateFinishAngle" command="SetDecimateFinishAngle" number_of_elements="1" default_values="22">
        <DoubleRangeDomain name="range" min="0" max="60"/>
        <Documentation>Triangles below this angle get a last flip or collapse (degrees, [0, 60); 0 off). Default 22.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="DecimateBlocks" command="SetDecimateBlocks" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64"/>
        <Documentation>Blocks the decimation runs in parallel, then their seams ([0, 64]; 0: serial under 100,000 triangles, else 2 per 800,000 triangles begun, at most 8; 1: serial). The mesh depends on it, never on the thread count. Default 0.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DecimateMaximumEdge" command="SetDecimateMaximumEdge" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Longest edge a collapse may make, in voxels (0: none, else at least 1). Default 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DecimateThicknessFactor" command="SetDecimateThicknessFactor" number_of_elements="1" default_values="2">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Thickness sizing of the decimation: no edge grows beyond this multiple of
        the local thickness of its material layer (the distance to the nearest facing sheet), so
        that thin layers are not bridged by flat tets: 0 (off) or in [0.5, 1e6]. Default 2.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumWedgeAngle" command="SetMinimumWedgeAngle" number_of_elements="1" default_values="20">
        <DoubleRangeDomain name="range" min="0" max="120"/>
        <Documentation>The smallest angle of a material's sector around a surface edge that
        fairing and decimation may leave (degrees, [0, 120)). A material wedge bounds the
        dihedral angles of its tets there, and a wedge near 0 is a fold TetGen fails on. Default 20.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="RadiusEdgeRatio" command="SetRadiusEdgeRatio" number_of_elements="1" default_values="1.414">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>TetGen's radius-edge ratio bound (-q); 0 turns quality refinement off. Default 1.414.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinDihedralAngle" command="SetMinDihedralAngle" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="70"/>
        <Documentation>TetGen's dihedral-angle bound (degrees); 0 (default): TetGen's own.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxVolume" command="SetMaxVolume" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Largest tet volume (input units cubed); 0 (default): none.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="KeepBoundary" command="SetKeepBoundary" number_of_elements="1" default_values="-1">
        <EnumerationDomain name="enum">
          <Entry value="-1" text="Recipe (keep a decimated or remeshed surface)"/>
          <Entry value="0" text="Split"/>
          <Entry value="1" text="Keep"/>
        </EnumerationDomain>
        <Documentation>Whether TetGen keeps the surface as it is (-Y). Default: the recipe's
        choice (keep it when it was decimated or remeshed).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="InteriorEdgeFactor" command="SetInteriorEdgeFactor" number_of_elements="1" default_values="-1">
        <DoubleRangeDomain name="range" min="-1" max="1000"/>
        <Documentation>Interior tet size as a factor of the mean surface edge. -1 (default): the
        recipe's 1.6 on decimated or remeshed surfaces without a max volume, else off; 0: off.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Blocks" command="SetBlocks" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="64"/>
        <Documentation>TetGen in this many blocks at once, cut along voxel planes across the
        longest axis: the cut planes are meshed once as seams that every block keeps face for
        face, and the blocks merge into one conforming mesh (the improvement then runs on the
        whole mesh). Default 1 (one TetGen run). Not with electrodes or extra points.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InteriorLattice" command="SetInteriorLattice" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Seed the inside with a body-centred cubic lattice where one volume bound
        sets the size. Default on.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LatticeSpacing" command="SetLatticeSpacing" number_of_elements="1" default_values="0.95">
        <DoubleRangeDomain name="range" min="0.05" max="10"/>
        <Documentation>Lattice cube edge as a factor of the volume bound's regular tet edge. Default 0.95.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LatticeClearance" command="SetLatticeClearance" number_of_elements="1" default_values="0.8">
        <DoubleRangeDomain name="range" min="0.25" max="10"/>
        <Documentation>Smallest distance of a lattice point from the surface, in spacings. Default 0.8.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ExtraPoints" command="AddExtraPoint" clean_command="RemoveAllExtraPoints"
                            repeat_command="1" number_of_elements_per_command="3" number_of_elements="0">
        <Documentation>Points (x y z) that become mesh nodes and stay where they are. Empty by default.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Electrodes" command="AddElectrode" clean_command="RemoveAllElectrodes"
                            repeat_command="1" number_of_elements_per_command="5" number_of_elements="0">
        <Documentation>Electrodes, five numbers each: position x y z, radius and target edge
        length (as in BioMesh Tetrahedralize). Empty by default.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaterialSizes" command="SetMaterialSize" clean_command="RemoveAllMaterialSizes"
                            repeat_command="1" number_of_elements_per_command="2" number_of_elements="0">
        <Documentation>Pairs (label, target edge length) of per-material sizes. Empty by default.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Gradation" command="SetGradation" number_of_elements="1" default_values="1.3">
        <DoubleRangeDomain name="range" min="1" max="10"/>
        <Documentation>Growth of the electrode and material sizes away from where they are set, in (1, 10]. Default 1.3.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TimeLimit" command="SetTimeLimit" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Wall-clock limit of each TetGen run in seconds; 0 (default): none.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="LabelAgreement" command="SetLabelAgreement" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Measure the fraction of voxel centres in a tet of their label (field array
        LabelAgreement). Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Improve" command="SetImprove" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Mesh improvement after TetGen. Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ImproveMethod" command="SetImproveMethod" number_of_elements="1" default_values="4">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Laplacian"/>
          <Entry value="1" text="Smart Laplacian"/>
          <Entry value="2" text="Untangle"/>
          <Entry value="3" text="Shape"/>
          <Entry value="4" text="Full"/>
        </EnumerationDomain>
        <Documentation>Improvement method (as in BioMesh Improve Mesh). Default Full.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ImproveIterations" command="SetImproveIterations" number_of_elements="1" default_values="20">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Improvement sweeps. Default 20.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SlideSurfaceNodes" command="SetSlideSurfaceNodes" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Surface and interface nodes slide within the surface during improvement
        (off: they stay). Default on.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CreaseAngle" command="SetCreaseAngle" number_of_elements="1" default_values="10">
        <DoubleRangeDomain name="range" min="0" max="90"/>
        <Documentation>Surface nodes on creases sharper than this (degrees) stay. Default 10.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Envelope" command="SetEnvelope" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="0.5"/>
        <Documentation>Where sliding is not enough, the improvement's passes over the worst tets
        may move surface and interface nodes (junction curves and corners too) off the surface,
        up to this many voxels; the outer boundary moves outwards only where no other part of it
        lies within four times that outside. Default 0.5 (half a voxel); 0: surface
        nodes stay on the surface.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Fallback" command="SetFallback" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Where the chosen route cannot give TetGen a surface with one label per
        region (the surface check or the region labels fail), mesh the volume again by the next
        safer route, with a warning naming the place: surface nets or remeshing, then the default
        stair-step route (fair, decimate), then the exact stair-step surface. Default on; off:
        stop with the error.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="QualityArrays" command="SetQualityArrays" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Per-cell Verdict metrics on the output mesh. Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HistogramBins" command="SetHistogramBins" number_of_elements="1" default_values="20">
        <IntRangeDomain name="range" min="1" max="10000"/>
        <Documentation>Bins of the scaled-Jacobian histogram. Default 20.</Documentation>
      </IntVectorProperty>

      <OutputPort name="Mesh" index="0"/>
      <OutputPort name="Quality" index="1"/>
      <OutputPort name="Histogram" index="2"/>
      <OutputPort name="Report" index="3"/>
      <OutputPort name="Quality before improvement" index="4"/>
      <PropertyGroup label="Labels">
        <Property name="SelectInputScalars"/>
        <Property name="BackgroundLabel"/>
        <Property name="KeepLabels"/>
        <Property name="ResampleFactor"/>
      </PropertyGroup>
      <PropertyGroup label="Surface">
        <Property name="Extraction"/>
        <Property name="NetsIterations"/>
        <Property name="SquareFaces"/>
        <Property name="Fair"/>
        <Property name="FairIterations"/>
        <Property name="Remesh"/>
        <Property name="RemeshEdge"/>
        <Property name="RemeshMaxEdge"/>
        <Property name="RemeshAdaptivity"/>
        <Property name="Decimate"/>
        <Property name="TargetReduction"/>
        <Property name="DecimateMinimumAngle"/>
        <Property name="DecimateFinishAngle"/>
        <Property name="DecimateBlocks"/>
        <Property name="DecimateMaximumEdge"/>
        <Property name="DecimateThicknessFactor"/>
        <Property name="MinimumWedgeAngle"/>
      </PropertyGroup>
      <PropertyGroup label="TetGen">
        <Property name="RadiusEdgeRatio"/>
        <Property name="MinDihedralAngle"/>
        <Property name="MaxVolume"/>
        <Property name="KeepBoundary"/>
        <Property name="InteriorEdgeFactor"/>
        <Property name="Blocks"/>
        <Property name="InteriorLattice"/>
        <Property name="LatticeSpacing"/>
        <Property name="LatticeClearance"/>
        <Property name="ExtraPoints"/>
        <Property name="Electrodes"/>
        <Property name="MaterialSizes"/>
        <Property name="Gradation"/>
        <Property name="TimeLimit"/>
      </PropertyGroup>
      <PropertyGroup label="Checks and improvement">
        <Property name="LabelAgreement"/>
        <Property name="Improve"/>
        <Property name="ImproveMethod"/>
        <Property name="ImproveIterations"/>
        <Property name="SlideSurfaceNodes"/>
        <Property name="CreaseAngle"/>
        <Property name="Envelope"/>
        <Property name="Fallback"/>
        <Property name="QualityArrays"/>
        <Property name="HistogramBins"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
