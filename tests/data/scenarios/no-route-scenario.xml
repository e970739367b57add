<!-- The second scenario is a 2 westward current against a 0.5 vehicle going
     east: no route exists there, so none serves both. -->
<mission name="no-route-scenario">
  <region xmin="0" xmax="10" ymin="-4" ymax="4"/>
  <start x="0" y="0" time="0"/>
  <goal x="10" y="0"/>
  <grid sectors="3" spacing="0.8"/>
  <vehicle speed="0.5"/>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>
  <scenarios>
    <current name="jet" model="meandering_jet"/>
    <current name="westward-gale" model="uniform" u="-2"/>
  </scenarios>
</mission>
