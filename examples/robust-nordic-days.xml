<!-- The Lofoten crossing of lofoten-roms.xml planned for three steady oceans:
     each daily mean of MET Norway's Nordic-4km forecast (2016-02-02, -03 and
     -04, 12Z) held fixed. record="N" takes one time record (0-based) of the
     files as a steady field. -->
<mission name="robust-nordic-days">
  <region lon_min="12.7" lon_max="13.9" lat_min="66.8" lat_max="67.35"/>
  <start lon="13.45" lat="66.95" time="2016-02-02T12:00:00Z"/>
  <goal lon="13.0" lat="67.2"/>
  <grid sectors="3" spacing="4000"/>                  <!-- m: the forecast's own 4 km -->
  <vehicle speed="0.35" bottom_margin="10"/>          <!-- m/s through the water; m kept above the sea floor -->
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>
  <scenarios objective="worst">
    <current name="2016-02-02" model="netcdf" record="0"><file path="data/Nordic_subset.nc"/></current>
    <current name="2016-02-03" model="netcdf" record="1"><file path="data/Nordic_subset.nc"/></current>
    <current name="2016-02-04" model="netcdf" record="2"><file path="data/Nordic_subset.nc"/></current>
  </scenarios>
  <search algorithm="astar"/>
</mission>
