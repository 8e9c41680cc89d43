<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshHexLayerInsertion" class="vtkBioMeshHexLayerInsertion" label="BioMesh Hex Layer Insertion">
      <Documentation short_help="Make a hex mesh conform to a triangle surface by inserting two layers of hexes along it."
                     long_help="Shepherd's pillowing as in the BioMesh3D paper: mark the hexes the surface cuts, split the mesh into two sides, pull them apart and fill the gap with two layers of hexes whose shared nodes lie on the surface.">
        Inserts two layers of hexahedra along a closed or open triangle surface into a hex
        mesh (from BioMesh Hex From Labels, or a regular grid), so that the result conforms to
        the surface: every interior quad is shared by two hexes, and the nodes between the new
        layers lie on the surface. The hexes the surface cuts join Side 1 (inside a closed
        surface, or behind an open one) or Side 2. The hexes around the new layers are then
        untangled and shape-optimised with the surface nodes sliding on the surface. Output cell
        arrays: Material, Side (1 or 2); point array OnSurface. Apply again with a second
        surface to add another interface (e.g. skull, then cranial cavity): the input's
        OnSurface nodes stay where they are, and with the side labels the nodes of earlier
        material interfaces too.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
        </DataTypeDomain>
        <Documentation>A hex mesh: an unstructured grid of hexahedra or voxels, or an image grid.</Documentation>
      </InputProperty>
      <InputProperty name="Surface" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>The triangle surface the mesh should conform to (closed or open, not
        self-intersecting), e.g. from BioMesh Decimate or BioMesh Ellipsoid.</Documentation>
      </InputProperty>
      <IntVectorProperty name="IntersectedSide" command="SetIntersectedSide" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="1" text="Side 1 (inside)"/>
          <Entry value="2" text="Side 2 (outside)"/>
        </EnumerationDomain>
        <Documentation>Which side the hexes cut by the surface join (default Side 1, the inside).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Keep" command="SetKeep" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Both sides"/>
          <Entry value="1" text="Side 1 (inside)"/>
          <Entry value="2" text="Side 2 (outside)"/>
        </EnumerationDomain>
        <Documentation>Which hexes the output keeps (default both; Side 1 drops the mesh outside, as the paper does outside the skull).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Materials" command="SetMaterials" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="From the side labels"/>
          <Entry value="1" text="Regions of a label grid"/>
        </EnumerationDomain>
        <Documentation>How the input's materials follow the surface (default From the side labels: Side1Label and Side2Label). Regions of a label grid (e.g. BioMesh Hex From Labels' output with several labels): each material stays on the side where most of its hexes lie, hexes on the other side take their side's nearest such material, the layers their side's, and the nodes of the input's material interfaces that the surface replaces move (the others stay); the side labels are not used.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Side1Label" command="SetSide1Label" number_of_elements="1" default_values="1">
        <Documentation>Material of the side-1 hexes and their new layer; negative keeps the input's Material (default 1).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Side2Label" command="SetSide2Label" number_of_elements="1" default_values="-1">
        <Documentation>Material of the side-2 hexes and their new layer; negative (default) keeps the input's Material (0 without one).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Offset" command="SetOffset" number_of_elements="1" default_values="0.35" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="0.5"/>
        <Documentation>Distance of the pulled-apart interface nodes from the surface, as a fraction of the local hex size, in (0, 0.5) (default 0.35).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Improve" command="SetImprove" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Untangle and shape-optimise the hexes around the new layers (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfIterations" command="SetNumberOfIterations" number_of_elements="1" default_values="30" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Sweeps of the improvement (default 30; they stop earlier once converged).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Rings" command="SetRings" number_of_elements="1" default_values="3" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="20"/>
        <Documentation>How many rings of hexes around the new layers the improvement may move (default 3).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CheckIntersections" command="SetCheckIntersections" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Refuse a self-intersecting surface, naming the triangles (default on).</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Sides">
        <Property name="IntersectedSide"/>
        <Property name="Keep"/>
        <Property name="Materials"/>
        <Property name="Side1Label"/>
        <Property name="Side2Label"/>
      </PropertyGroup>
      <PropertyGroup label="Layers and improvement">
        <Property name="Offset"/>
        <Property name="Improve"/>
        <Property name="NumberOfIterations"/>
        <Property name="Rings"/>
        <Property name="CheckIntersections"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
