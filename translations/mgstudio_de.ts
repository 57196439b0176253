<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de_DE">
<context>
    <name>mg::editor::MainWindow</name>
    <message>
        <source>%1 - Motion Graph Studio</source>
        <translation>%1 - Motion Graph Studio</translation>
    </message>
    <message>
        <source>%1 joints</source>
        <translation>%1 Gelenke</translation>
    </message>
    <message>
        <source>%1 markers</source>
        <translation>%1 Marker</translation>
    </message>
    <message>
        <source>%1: %2 frames at %3 Hz, %4</source>
        <translation>%1: %2 Bilder mit %3 Hz, %4</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <source>&amp;Open take...</source>
        <translation>Aufnahme &amp;öffnen...</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <source>&amp;Reset camera</source>
        <translation>Kamera &amp;zurücksetzen</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <source>Could not open the file</source>
        <translation>Die Datei konnte nicht geöffnet werden</translation>
    </message>
    <message>
        <source>Loading %1...</source>
        <translation>Lade %1...</translation>
    </message>
    <message>
        <source>Motion Graph Studio</source>
        <translation>Motion Graph Studio</translation>
    </message>
    <message>
        <source>Open a take: BVH, ASF/AMC, C3D or Vicon Nexus CSV (File &gt; Open)</source>
        <translation>Öffnen Sie eine Aufnahme: BVH, ASF/AMC, C3D oder Vicon-Nexus-CSV (Datei &gt; Öffnen)</translation>
    </message>
    <message>
        <source>Open take</source>
        <translation>Aufnahme öffnen</translation>
    </message>
    <message>
        <source>Play / pause (Space)</source>
        <translation>Abspielen / Pause (Leertaste)</translation>
    </message>
    <message>
        <source>Takes (*.bvh *.amc *.asf *.c3d *.csv);;All files (*)</source>
        <translation>Aufnahmen (*.bvh *.amc *.asf *.c3d *.csv);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>frame %1 / %2   %3 s</source>
        <translation>Bild %1 / %2   %3 s</translation>
    </message>
    <message>
        <source>no take</source>
        <translation>keine Aufnahme</translation>
    </message>
</context>
<context>
    <name>mg::editor::VtkViewport</name>
    <message>
        <source>The 3-D view needs OpenGL 3.2 or newer; this display offers %1.</source>
        <translation>Die 3D-Ansicht braucht OpenGL 3.2 oder neuer; diese Anzeige bietet %1.</translation>
    </message>
</context>
</TS>
