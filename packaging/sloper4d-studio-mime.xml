<?xml version="1.0" encoding="UTF-8"?>
<!-- The studio's project file (an SQLite database beside the sequence), so file managers
     open it with the studio on a double click. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-sloper4d-project">
    <comment>SLOPER4D Studio project</comment>
    <sub-class-of type="application/vnd.sqlite3"/>
    <generic-icon name="sloper4d-studio"/>
    <glob pattern="*.s4dproj"/>
  </mime-type>
</mime-info>
