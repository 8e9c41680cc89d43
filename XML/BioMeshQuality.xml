<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshQuality" class="vtkBioMeshQuality" label="BioMesh Quality">
      <Documentation short_help="Verdict quality of tets and hexes, per cell and per material."
                     long_help="Cell arrays of quality metrics, a table per material and a scaled-Jacobian histogram.">
        Computes for every tetrahedron and hexahedron the Verdict scaled Jacobian, aspect ratio,
        shape and volume, and the minimum and maximum dihedral angles (from face normals). Output
        1 is a table with the low, average and high value of each metric over all cells and per
        Material; output 2 is a histogram of the scaled Jacobian, overall and per material.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>A tetrahedral or hexahedral mesh, ideally with the cell array Material.</Documentation>
      </InputProperty>
      <IntVectorProperty name="HistogramBins" command="SetHistogramBins" number_of_elements="1" default_values="20">
        <IntRangeDomain name="range" min="1" max="10000"/>
        <Documentation>Number of bins of the scaled-Jacobian histogram, 1-10000 (default 20).</Documentation>
      </IntVectorProperty>
      <OutputPort name="Mesh" index="0"/>
      <OutputPort name="Quality Table" index="1"/>
      <OutputPort name="Scaled Jacobian Histogram" index="2"/>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
        <View type="SpreadSheetView" port="1"/>
        <View type="XYBarChartView" port="2"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
