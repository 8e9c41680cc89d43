<ServerManagerConfiguration>
  <ProxyGroup name="writers">
    <WriterProxy name="BioMeshGmshWriter" class="vtkBioMeshMeshWriter" label="Gmsh MSH (BioMesh3D)">
      <Documentation short_help="Gmsh MSH 4.1 (or 2.2): a physical volume per material, a physical surface per interface pair and outer boundary part, named after the labels.">Gmsh MSH 4.1 (or 2.2): a physical volume per material, a physical surface per interface pair and outer boundary part, named after the labels. Interfaces listed in Split Interfaces get separate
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
      <IntVectorProperty name="Format" command="SetFormat" number_of_elements="1" default_values="0" panel_visibility="never">
        <Documentation>The format this proxy writes (fixed).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MshVersion" command="SetMshVersion" number_of_elements="1" default_values="4.1">
        <Documentation>Gmsh format version: 4.1 (default) or 2.2.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SplitInterfaces" command="AddSplitInterface" clean_command="RemoveAllSplitInterfaces"
                         repeat_command="1" number_of_elements_per_command="2" number_of_elements="0">
        <Documentation>Pairs of material labels whose interface nodes are duplicated, one copy
        per side. Empty by default.</Documentation>
      </IntVectorProperty>
      <Hints>
        <WriterFactory extensions="msh" file_description="Gmsh MSH (BioMesh3D)"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
