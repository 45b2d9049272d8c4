<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.sloper4d.Studio</id>
  <metadata_license>CC0-1.0</metadata_license>
  <name>SLOPER4D Studio</name>
  <summary>Annotate and review scene-aware 4D human capture</summary>
  <description>
    <p>
      SLOPER4D Studio turns raw SLOPER4D captures (LiDAR, camera video and IMU motion capture
      of a performer) into dataset-grade ground truth: synchronisation, calibration, person
      tracks, human points and SMPL motion, reviewed frame by frame.
    </p>
    <p>
      Every step also runs headless for batch jobs, and plugins add importers, exporters and
      actions.
    </p>
  </description>
  <launchable type="desktop-id">org.sloper4d.Studio.desktop</launchable>
  <provides>
    <binary>sloper4d-studio</binary>
    <mediatype>application/x-sloper4d-project</mediatype>
  </provides>
  <categories>
    <category>Science</category>
    <category>Graphics</category>
  </categories>
  <developer_name>SLOPER4D Studio developers</developer_name>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="@PROJECT_VERSION@" date="2026-12-13"/>
  </releases>
</component>
