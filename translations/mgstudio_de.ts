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
        <source>%1 s (%2, confidence %3)</source>
        <translation>%1 s (%2, Konfidenz %3)</translation>
    </message>
    <message>
        <source>%1: %2 frames at %3 Hz, %4</source>
        <translation>%1: %2 Bilder mit %3 Hz, %4</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>&amp;Bearbeiten</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <source>&amp;Open take or project...</source>
        <translation>Aufnahme oder Projekt &amp;öffnen...</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>&amp;Wiederholen</translation>
    </message>
    <message>
        <source>&amp;Reset camera</source>
        <translation>Kamera &amp;zurücksetzen</translation>
    </message>
    <message>
        <source>&amp;Save project</source>
        <translation>Projekt &amp;speichern</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>&amp;Rückgängig</translation>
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
        <source>Open project</source>
        <translation>Projekt öffnen</translation>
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
        <source>Save project</source>
        <translation>Projekt speichern</translation>
    </message>
    <message>
        <source>Saved %1</source>
        <translation>%1 gespeichert</translation>
    </message>
    <message>
        <source>Sensor signal</source>
        <translation>Sensorsignal</translation>
    </message>
    <message>
        <source>Sync</source>
        <translation>Synchronisation</translation>
    </message>
    <message>
        <source>Take / sensor</source>
        <translation>Aufnahme / Sensor</translation>
    </message>
    <message>
        <source>Takes and projects (*.mgproj *.bvh *.amc *.asf *.c3d *.csv);;All files (*)</source>
        <translation>Aufnahmen und Projekte (*.mgproj *.bvh *.amc *.asf *.c3d *.csv);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Takes</source>
        <translation>Aufnahmen</translation>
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
<context>
    <name>mg::editor::SignalPlot</name>
    <message>
        <source>Drag sideways to move the measured signal (changes the sync offset; Ctrl+Z undoes)</source>
        <translation>Zur Seite ziehen, um das gemessene Signal zu verschieben (ändert den Zeitversatz; Strg+Z macht es rückgängig)</translation>
    </message>
    <message>
        <source>measured |a| (blue, offset %1 s)   virtual |a| (orange)</source>
        <translation>gemessen |a| (blau, Versatz %1 s)   virtuell |a| (orange)</translation>
    </message>
</context>
<context>
    <name>QObject</name>
    <message>
        <source>Change sync offset</source>
        <translation>Zeitversatz ändern</translation>
    </message>
</context>
</TS>
