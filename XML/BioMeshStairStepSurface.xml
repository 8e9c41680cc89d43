<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshStairStepSurface" class="vtkBioMeshStairStepSurface" label="BioMesh Stair-Step Surface">
      <Documentation short_help="Label image to the exact multi-material voxel boundary surface."
                     long_help="Every face between two voxels of different labels, once, with cell array Materials.">
        Builds one surface holding every face between two voxels of different labels exactly once
        (voxels outside the image count as background), with merged points at voxel corners and
        the cell array Materials: the two labels on either side of each face, smaller first; the
        face normal points from the first into the second. Every material's boundary is closed:
        the surface is a partition of space, ready for BioMesh Tetrahedralize.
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
        <Documentation>Integer downsampling factor applied first, each output voxel taking the
        majority label of its factor^3 block (ties go to a non-background label). 1 (default):
        no resampling. The BioMesh3D paper resamples 512x512x111 to 111^3.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OutputTriangles" command="SetOutputTriangles" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Output two triangles per voxel face (default) or one quad.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SquareFaces" command="SetSquareFaces" number_of_elements="1" default_values="2" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off"/>
          <Entry value="1" text="On"/>
          <Entry value="2" text="Auto"/>
        </EnumerationDomain>
        <Documentation>Anisotropic voxels: cut each voxel face into near-square pieces, every
        edge along an axis into round(spacing / smallest spacing) equal parts, so that the faces
        along a CT's coarse slice axis are not slivers (0.7 x 0.7 x 2.5 mm voxels: triangles of
        15.6 degrees, which leave decimation no collapse within its angle floor). The shape is
        unchanged: the new points lie exactly on the voxel edges. Auto (default, as BioMesh
        Labels To Tets) cuts when the faces' triangles would have an angle below 22 degrees (a
        spacing ratio above 2.48); On cuts any anisotropic voxels; Off never.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Labels">
        <Property name="SelectInputScalars"/>
        <Property name="BackgroundLabel"/>
        <Property name="KeepLabels"/>
      </PropertyGroup>
      <PropertyGroup label="Resolution and output">
        <Property name="ResampleFactor"/>
        <Property name="OutputTriangles"/>
        <Property name="SquareFaces"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
