<!-- A Slocum-type glider crossing the Norwegian Coastal Current west of Bodø:
     from the shallow inshore side (68 m of water, where the dives are cut short
     by the bottom) to 250 m deep water offshore, 34 km to the north-west.
     Current: MET Norway's Nordic-4km ROMS forecast (curvilinear 4 km grid, 35
     s-levels, daily means 2016-02-02T12Z .. 2016-02-04T12Z); the route must
     arrive before the last record. docs/examples.md describes the result. -->
<mission name="lofoten-roms">
  <region lon_min="12.7" lon_max="13.9" lat_min="66.8" lat_max="67.35"/>
  <start lon="13.45" lat="66.95" time="2016-02-02T12:00:00Z"/>
  <goal lon="13.0" lat="67.2"/>
  <grid sectors="3" spacing="2000"/>                  <!-- m -->
  <vehicle speed="0.35" bottom_margin="10"/>          <!-- m/s through the water; m kept above the sea floor -->
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>   <!-- the paper's Table I: 20 yo-yo bands -->
  <current model="netcdf">
    <file path="data/Nordic_subset.nc"/>
  </current>
  <search algorithm="astar"/>
  <guidance model="slocum"/>
</mission>
