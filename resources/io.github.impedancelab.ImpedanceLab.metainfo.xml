<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.impedancelab.ImpedanceLab</id>
  <metadata_license>CC0-1.0</metadata_license>
  <name>Impedance Lab</name>
  <summary>Simulate and tune the impedance control of a two-link arm</summary>
  <description>
    <p>
      Impedance Lab is an interactive simulator for learning and tuning impedance control. A planar
      two-link arm follows a Cartesian trajectory under computed-torque control; a wall, a one-sided
      spring-damper, stands in its way; a position-based impedance filter bends the reference so
      that the contact force stays a few newtons instead of growing to hundreds.
    </p>
    <p>Features:</p>
    <ul>
      <li>Live scene: drag the wall, turn it, pull the end effector, watch the arm move</li>
      <li>Every gain with a slider, a numeric field and its unit, and a stability verdict</li>
      <li>Plots of positions and contact force, with a ghost run without the filter beside it</li>
      <li>Export of plots and data, and a command line program for headless runs</li>
    </ul>
  </description>
  <launchable type="desktop-id">io.github.impedancelab.ImpedanceLab.desktop</launchable>
  <provides>
    <binary>impedance-lab</binary>
    <binary>impedance-lab-cli</binary>
  </provides>
  <categories>
    <category>Engineering</category>
    <category>Science</category>
  </categories>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-13"/>
  </releases>
</component>
