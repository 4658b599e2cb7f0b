<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metadata: how software centres list the station. -->
<component type="desktop-application">
  <id>io.github.reloki.Station</id>
  <metadata_license>CC0-1.0</metadata_license>
  <name>ReLoki Station</name>
  <summary>Ground station for ReLoki UWB relative-localisation boards</summary>
  <description>
    <p>
      ReLoki Station connects to ReLoki boards over USB serial, recomputes
      every neighbour's bearing from the raw phase differences of the
      board's four-antenna array, and shows, records and configures what
      the boards see.
    </p>
    <ul>
      <li>Live phase, range and rate plots and a 3D view of each board's neighbours</li>
      <li>Session recording and replay through the same pipeline, CSV and MCAP export</li>
      <li>A board configuration editor with read-back, calibration and pan/tilt sweep wizards</li>
      <li>Built-in simulated boards, and the reloki command-line tool for scripts</li>
    </ul>
  </description>
  <launchable type="desktop-id">reloki-station.desktop</launchable>
  <provides>
    <binary>reloki-station</binary>
    <binary>reloki</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
    <category>Electronics</category>
  </categories>
  <keywords>
    <keyword>UWB</keyword>
    <keyword>PDoA</keyword>
    <keyword>localisation</keyword>
    <keyword>bearing</keyword>
  </keywords>
  <releases>
    <release version="0.1.0" date="2026-12-24"/>
  </releases>
  <content_rating type="oars-1.1"/>
</component>
