<ServerManagerConfiguration>
  <ProxyGroup name="writers">
    <WriterProxy name="BioMeshMaterialSurfacesWriter" class="vtkBioMeshMeshWriter" label="Closed surface per material, STL/OFF/VTP (BioMesh3D)">
      <Documentation short_help="One closed, outward-oriented triangulated surface per material (BASE_material_LABEL.stl, .off or .vtp), e.g. for boundary-element methods.">One closed, outward-oriented triangulated surface per material (BASE_material_LABEL.stl, .off or .vtp), e.g. for boundary-element methods. Interfaces listed in Split Interfaces get separate
      nodes on either side (for contact or jump conditions).</Documentation>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>A tet or hex mesh with the cell array Material.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The file to write.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Format" command="SetFormat" number_of_elements="1" default_values="4" panel_visibility="never">
        <Documentation>The format this proxy writes (fixed).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PerInterface" command="SetPerInterface" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Write one surface per interface between two materials and per outer
        boundary part (BASE_interface_material_1_material_2.stl, BASE_boundary_material_1.stl)
        instead of one closed surface per material.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SplitInterfaces" command="AddSplitInterface" clean_command="RemoveAllSplitInterfaces"
                         repeat_command="1" number_of_elements_per_command="2" number_of_elements="0">
        <Documentation>Pairs of material labels whose interface nodes are duplicated, one copy
        per side. Empty by default.</Documentation>
      </IntVectorProperty>
      <Hints>
        <WriterFactory extensions="stl off vtp" file_description="Closed surface per material, STL/OFF/VTP (BioMesh3D)"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
