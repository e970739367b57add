<!-- A deep-diving glider from the Lofoten Basin (1740 m of water) to the
     Vesterålen slope (1320 m), 138 km to the north-east. The time-optimal route
     turns south-east into the Norwegian Atlantic Slope Current and rides it.
     Current: MET Norway's Arctic-20km ROMS interpolated to 17 z-levels (0-3000 m)
     on a polar stereographic 20 km grid, daily means 2016-02-01T12Z ..
     2016-02-05T12Z; the sea ice lies far to the north-east: open water.
     docs/examples.md describes the result. -->
<mission name="arctic-zlevels">
  <region lon_min="10.0" lon_max="15.5" lat_min="67.7" lat_max="69.8"/>
  <start lon="11.2" lat="68.4" time="2016-02-01T12:00:00Z"/>
  <goal lon="14.2" lat="69.0"/>
  <grid sectors="3" spacing="10000"/>                 <!-- m -->
  <vehicle speed="0.5" bottom_margin="10"/>           <!-- m/s through the water; m kept above the sea floor -->
  <dive_profiles z_min="0" z_max="1000" z_climb_to_max="100" z_min_range="200"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>   <!-- 21 yo-yo bands, 0-200 m .. 100-1000 m -->
  <current model="netcdf">
    <file path="data/Arctic20_1to5Feb_2016.nc"/>
  </current>
  <search algorithm="astar"/>
</mission>
