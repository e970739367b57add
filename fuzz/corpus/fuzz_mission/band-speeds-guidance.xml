<mission name="paper-coarse-band-speeds">
  <region xmin="0" xmax="10" ymin="-4" ymax="4"/>
  <start x="0" y="0" time="0"/>
  <goal x="10" y="0"/>
  <grid sectors="3" spacing="0.8"/>
  <vehicle speed="0.5">
    <band_speed dive_to_min="150" speed="0.55"/>
    <band_speed climb_to_max="10" dive_to_max="150" speed="0.5"/>
    <band_speed speed="0.45"/>
  </vehicle>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>
  <current model="meandering_jet"/>
  <guidance model="slocum" surface_interval="1" surface_time="0.05" waypoint_radius="0.1" band_change_cost="0.2"/>
  <search algorithm="astar" refine="off"/>
</mission>
