<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshHexFromLabels" class="vtkBioMeshHexFromLabels" label="BioMesh Hex From Labels">
      <Documentation short_help="Label image to a conformal hex mesh, one hex per voxel."
                     long_help="One hexahedron per (resampled) voxel of the kept labels, nodes shared between materials, cell array Material.">
        Turns a label image into an unstructured grid of hexahedra: one hex per voxel (or per
        block of Resample Factor^3 voxels, labelled by majority vote) of the kept labels. Nodes
        are shared by every hex that touches them, so the mesh is conformal across materials.
        The cell array Material holds the labels. Follow with BioMesh Improve Mesh to smooth
        the stair steps, or with BioMesh Hex Layer Insertion to make the mesh conform to a
        surface.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any" number_of_components="1"/>
        <Documentation>A label volume (image with an integer label array).</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Labels" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The label array (point or cell data of the image).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="ResampleFactor" command="SetResampleFactor" number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1" max="64"/>
        <Documentation>Majority-vote downsampling: one hex per block of this many voxels along
        each axis (default 1: one hex per voxel). A 1 mm CT with 2 gives 2 mm hexes.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="KeepLabels" command="AddKeepLabel" clean_command="RemoveAllKeepLabels"
                         repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Labels to mesh; empty (default): every label except the background.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BackgroundLabel" command="SetBackgroundLabel" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>The label left out of the mesh (default 0), unless Include Background is on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IncludeBackground" command="SetIncludeBackground" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Mesh the background label too, filling the whole box (default off).</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Labels">
        <Property name="SelectInputScalars"/>
        <Property name="KeepLabels"/>
        <Property name="BackgroundLabel"/>
        <Property name="IncludeBackground"/>
      </PropertyGroup>
      <PropertyGroup label="Resolution">
        <Property name="ResampleFactor"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
