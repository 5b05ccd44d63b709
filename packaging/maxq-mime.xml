<?xml version="1.0" encoding="UTF-8"?>
<!-- MaxQ's file types (shared-mime-info), opened by the workbench maxq. The extensions keep the
     original program's capitals; .Mod is matched with its capital only, so tracker music
     (*.mod, audio/x-mod) keeps its type. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-maxq-input">
    <sub-class-of type="text/plain"/>
    <comment>MaxQ input file</comment>
    <acronym>Inp</acronym>
    <generic-icon name="text-x-generic"/>
    <glob pattern="*.Inp"/>
  </mime-type>
  <mime-type type="application/x-maxq-systems">
    <sub-class-of type="text/plain"/>
    <comment>MaxQ systems file</comment>
    <acronym>Qdr</acronym>
    <generic-icon name="text-x-generic"/>
    <glob pattern="*.Qdr"/>
  </mime-type>
  <mime-type type="application/x-maxq-modal">
    <sub-class-of type="text/plain"/>
    <comment>MaxQ modal data file</comment>
    <generic-icon name="text-x-generic"/>
    <glob pattern="*.Mod" case-sensitive="true" weight="60"/>
  </mime-type>
</mime-info>
