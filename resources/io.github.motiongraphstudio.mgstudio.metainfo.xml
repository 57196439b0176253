<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.motiongraphstudio.mgstudio</id>
  <name>Motion Graph Studio</name>
  <summary>Build, inspect and test motion graphs from motion capture and worn sensors</summary>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <description>
    <p>Motion Graph Studio imports optical motion capture (C3D, Acclaim ASF/AMC, BVH, Vicon Nexus
    CSV) with accelerometer takes recorded during the same performance, builds motion graphs and
    drives them live from game controllers.</p>
  </description>
  <launchable type="desktop-id">mgstudio.desktop</launchable>
  <provides>
    <binary>mgstudio</binary>
    <binary>mgtool</binary>
  </provides>
  <releases>
    <release version="0.1.0" date="2026-12-13"/>
  </releases>
</component>
