<mission name="bad-current-and-scenarios">
  <region xmin="0" xmax="10" ymin="-4" ymax="4"/>
  <start x="0" y="0" time="0"/>
  <goal x="10" y="0"/>
  <grid sectors="3" spacing="0.8"/>
  <vehicle speed="0.5"/>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>
  <current model="meandering_jet"/>
  <scenarios>
    <current name="a" model="meandering_jet"/>
    <current name="b" model="meandering_jet" omega="0.3"/>
  </scenarios>
</mission>
