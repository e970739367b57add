<!-- The coarse paper mission (spacing 0.8) in ten variants of the jet, the
     expected objective: with a label cap and the threads executor, the
     incumbent plans more own optima than serially (regression test for the
     lower bound that took them). -->
<mission name="coarse-ten-jets-expected">
  <region xmin="0" xmax="10" ymin="-4" ymax="4"/>
  <start x="0" y="0" time="0"/>
  <goal x="10" y="0"/>
  <grid sectors="3" spacing="0.8"/>
  <vehicle speed="0.5"/>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>
  <scenarios objective="expected">
    <current name="jet-1" model="meandering_jet" omega="0.4" theta="1.5707963267948966" B0="1.2"/>
    <current name="jet-2" model="meandering_jet" omega="0.3" theta="1.5707963267948966" B0="1.2"/>
    <current name="jet-3" model="meandering_jet" omega="0.35" theta="1.5707963267948966" B0="1.2"/>
    <current name="jet-4" model="meandering_jet" omega="0.45" theta="1.5707963267948966" B0="1.2"/>
    <current name="jet-5" model="meandering_jet" omega="0.5" theta="1.5707963267948966" B0="1.2"/>
    <current name="jet-6" model="meandering_jet" omega="0.4" theta="0.7853981633974483" B0="1.2"/>
    <current name="jet-7" model="meandering_jet" omega="0.4" theta="2.356194490192345" B0="1.2"/>
    <current name="jet-8" model="meandering_jet" omega="0.4" theta="1.5707963267948966" B0="1.0"/>
    <current name="jet-9" model="meandering_jet" omega="0.4" theta="1.5707963267948966" B0="1.4"/>
    <current name="jet-10" model="meandering_jet" omega="0.35" theta="1.0471975511965976" B0="1.1"/>
  </scenarios>
  <search algorithm="astar"/>
</mission>
