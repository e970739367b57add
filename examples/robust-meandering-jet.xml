<!-- The paper's mission planned once for three possible jets: as published
     (meander frequency omega 0.4, phase theta pi/2), a slower meander
     oscillation (omega 0.3) and another phase (theta 0, in which the paper's
     own optimum cannot be flown). The route and its dive profiles are
     committed; the objective is the latest of the three arrivals. -->
<mission name="robust-meandering-jet">
  <region xmin="0" xmax="10" ymin="-4" ymax="4"/>
  <start x="0" y="0" time="0"/>
  <goal x="10" y="0"/>
  <grid sectors="3" spacing="0.4"/>
  <vehicle speed="0.5"/>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>
  <scenarios objective="worst">                     <!-- or expected: the weighted mean arrival -->
    <current name="paper" model="meandering_jet"/>  <!-- omega 0.4, theta pi/2 -->
    <current name="omega-0.3" model="meandering_jet" omega="0.3"/>
    <current name="theta-0" model="meandering_jet" theta="0"/>
  </scenarios>
  <search algorithm="astar"/>
</mission>
