<ServerManagerConfiguration>
  <ProxyGroup name="writers">
    <WriterProxy name="BioMeshExodusWriter" class="vtkBioMeshMeshWriter" label="Exodus II, blocks and side sets per material (BioMesh3D)">
      <Documentation short_help="Exodus II through VTK's writer, with one element block per material.">Exodus II through VTK's writer, with one element block per material. Interfaces listed in Split Interfaces get separate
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
      <IntVectorProperty name="Format" command="SetFormat" number_of_elements="1" default_values="5" panel_visibility="never">
        <Documentation>The format this proxy writes (fixed).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SplitInterfaces" command="AddSplitInterface" clean_command="RemoveAllSplitInterfaces"
                         repeat_command="1" number_of_elements_per_command="2" number_of_elements="0">
        <Documentation>Pairs of material labels whose interface nodes are duplicated, one copy
        per side. Empty by default.</Documentation>
      </IntVectorProperty>
      <Hints>
        <WriterFactory extensions="exo" file_description="Exodus II, block per material (BioMesh3D)"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
