<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="BioMeshPhantomSource" class="vtkBioMeshPhantomSource" label="BioMesh Phantom">
      <Documentation short_help="Synthetic segmented label volumes."
                     long_help="Makes a label volume (image with point array Labels) for trying the pipeline without data.">
        Synthetic segmented label volumes at any resolution and spacing. Nested Spheres:
        background 0 and concentric spheres 1, 2, 3. Torso: air 0, soft tissue 1, two lungs 2,
        a heart 3 touching both lungs, spine bone 4, blood pool 5 inside the heart. Liver: an
        organ 1 with a vessel 2 and a few stray single voxels 3. Balls: two overlapping balls 2
        and 3 sharing an interface disc inside a ball 1. Thin: sheets and tubes 1, 2 and 3 voxels
        thick (labels 2-7) in a tissue 1. Contacts: materials touching only along edges or at
        corners. Junctions: eight and four labels meeting at points. Random, Random Fine: seeded
        smooth random blobs. Thorax: 11 tissues (skin and fat 1, muscle 2, lungs 3 and 4,
        myocardium 5, ventricle blood pools 6 and 7, aorta 8, spine 9, sternum 10, thin ribs 11;
        at 512x512x111 voxels of 0.7x0.7x2.5 mm, a CT's size, the ribs are 4 voxels thick).
        Head: four nested, non-concentric shells, scalp 1, skull 2, CSF 3, brain 4 (the skull
        1.3 voxels thin at the temples at 64^3, 2.5-3 voxels at the top).
        Shapes scale with the volume.
      </Documentation>
      <IntVectorProperty name="PhantomType" command="SetPhantomType" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Nested Spheres"/>
          <Entry value="1" text="Torso"/>
          <Entry value="2" text="Liver"/>
          <Entry value="3" text="Balls"/>
          <Entry value="4" text="Thin"/>
          <Entry value="5" text="Contacts"/>
          <Entry value="6" text="Junctions"/>
          <Entry value="7" text="Random"/>
          <Entry value="8" text="Random Fine"/>
          <Entry value="9" text="Thorax"/>
          <Entry value="10" text="Head"/>
        </EnumerationDomain>
        <Documentation>Which phantom to make (default Torso).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Dimensions" command="SetDimensions" number_of_elements="3" default_values="64 64 64">
        <IntRangeDomain name="range" min="1 1 1" max="100000 100000 100000"/>
        <Documentation>Number of voxels along x, y and z, 1-100000 each (default 64 64 64).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Spacing" command="SetSpacing" number_of_elements="3" default_values="1 1 1">
        <DoubleRangeDomain name="range" min="0 0 0"/>
        <Documentation>Voxel size along x, y and z, e.g. in mm (default 1 1 1).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Origin" command="SetOrigin" number_of_elements="3" default_values="0 0 0" panel_visibility="advanced">
        <Documentation>Position of the centre of voxel (0,0,0) (default 0 0 0).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <Documentation>Seed of the random parts (the Liver phantom's stray voxels, the Random phantoms), default 1.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Phantom">
        <Property name="PhantomType"/>
        <Property name="Seed"/>
      </PropertyGroup>
      <PropertyGroup label="Grid">
        <Property name="Dimensions"/>
        <Property name="Spacing"/>
        <Property name="Origin"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
