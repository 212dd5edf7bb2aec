<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.pareworkbench.Workbench</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>BSD-3-Clause</project_license>
  <name>PARE Workbench</name>
  <summary>Align pairs of 3D scans and see why a registration worked or failed</summary>
  <description>
    <p>
      PARE Workbench registers two 3D scans (PLY, PCD, XYZ/CSV, NPY, KITTI .bin) with a learned
      engine (a LibTorch port of PARE-Net, ECCV 2024) or classical ones (FPFH + RANSAC, ICP).
    </p>
    <ul>
      <li>Superpoints, superpoint matches, point matches and every hypothesis on screen</li>
      <li>A hypothesis browser with candidate poses, runner-up warnings and a confidence figure</li>
      <li>Manual alignment from picked point pairs, ICP refinement, undo and redo</li>
      <li>Metrics against ground truth and exports: PLY, 4x4 transform, JSON, 3DMatch .log</li>
      <li>The same engines headless in the pare command-line tool</li>
    </ul>
  </description>
  <launchable type="desktop-id">io.github.pareworkbench.Workbench.desktop</launchable>
  <provides>
    <binary>pare-workbench</binary>
    <binary>pare</binary>
  </provides>
  <categories>
    <category>Graphics</category>
    <category>Science</category>
  </categories>
  <releases>
    <release version="0.1.0" date="2026-12-12"/>
  </releases>
  <content_rating type="oars-1.1"/>
</component>
