<!-- A small version of the paper's mission (2 sectors, spacing 1, 6 dive
     profiles) in three variants of the jet, for quick tests. -->
<mission name="small-k3">
  <region xmin="0" xmax="10" ymin="-4" ymax="4"/>
  <start x="0" y="0" time="0"/>
  <goal x="10" y="0"/>
  <grid sectors="2" spacing="1"/>
  <vehicle speed="0.5"/>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="2" n_dive_to_levels="3"/>
  <scenarios objective="worst">
    <current name="paper" model="meandering_jet"/>
    <current name="omega-0.3" model="meandering_jet" omega="0.3"/>
    <current name="theta-0" model="meandering_jet" theta="0"/>
  </scenarios>
</mission>
