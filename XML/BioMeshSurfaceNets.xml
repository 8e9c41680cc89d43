<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshSurfaceNets" class="vtkBioMeshSurfaceNets" label="BioMesh Surface Nets">
      <Documentation short_help="Label image to a smooth multi-material surface (constrained surface nets)."
                     long_help="Frisken's constrained elastic surface nets for all labels at once, with cell array Materials.">
        One vertex per voxel corner where labels differ and one quad (two triangles) per voxel
        face between two labels, as in BioMesh Stair-Step Surface, but with the vertices relaxed
        towards their neighbours while each stays in its own cell of the dual grid (half a voxel
        around its corner). Junction curves where three or more materials meet are relaxed
        along themselves and shared by every material touching them; every interface appears
        once with the cell array Materials (the two labels, smaller first). The result is a
        smooth partition of space without intersections, ready for BioMesh Remesh, BioMesh
        Decimate or BioMesh Tetrahedralize.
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
        <Documentation>Label of empty space (air); also assumed outside the image. Default 0.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="KeepLabels" command="AddKeepLabel" clean_command="RemoveAllKeepLabels"
                         repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Labels to keep; every other label is merged into the background. Empty
        (default): keep all labels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ResampleFactor" command="SetResampleFactor" number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1" max="64"/>
        <Documentation>Integer downsampling factor applied first (majority vote per block).
        Default 1: none.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfIterations" command="SetNumberOfIterations" number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="0" max="100000"/>
        <Documentation>Relaxation sweeps. Default 64: on spheres of 10-27 voxels radius the
        vertices end within 0.1 voxel RMS of the true surface (stair-step: 0.44). 0 gives the
        stair-step surface; at most 100000.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="RelaxationFactor" command="SetRelaxationFactor" number_of_elements="1" default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Fraction of the way each vertex moves towards the average of its
        neighbours per step, in (0, 1]. Default 0.5.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Taubin" command="SetTaubin" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Follow each relaxation step with Taubin's inflating step (pass band 0.1)
        so that convex parts do not shrink towards the inner side of their cells. Default on.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Constraint" command="SetConstraint" number_of_elements="1" default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="0.5"/>
        <Documentation>Half-width, in voxels, of the box each vertex stays in around its voxel
        corner. 0.5 (default, Frisken's constraint) is the vertex's whole dual cell; 0 gives the
        stair-step surface.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SmoothCurves" command="SetSmoothCurves" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Relax the vertices of junction curves (where three or more materials
        meet) along their curves. Default on; off keeps them at voxel corners.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OutputTriangles" command="SetOutputTriangles" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Output triangles (default; each quad split along the diagonal giving the
        better triangles, then checked for intersections) or the relaxed, non-planar quads.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Labels">
        <Property name="SelectInputScalars"/>
        <Property name="BackgroundLabel"/>
        <Property name="KeepLabels"/>
      </PropertyGroup>
      <PropertyGroup label="Relaxation">
        <Property name="ResampleFactor"/>
        <Property name="NumberOfIterations"/>
        <Property name="RelaxationFactor"/>
        <Property name="Taubin"/>
        <Property name="Constraint"/>
        <Property name="SmoothCurves"/>
        <Property name="OutputTriangles"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
