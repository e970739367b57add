<!-- A uniform current of 2 westward against a vehicle of speed 0.5 that must go
     east: no edge is feasible, so `auvplan plan` exits 3 with status no_route. -->
<mission name="no-route">
  <region xmin="0" xmax="10" ymin="-4" ymax="4"/>
  <start x="0" y="0"/>
  <goal x="10" y="0"/>
  <grid sectors="2" spacing="1"/>
  <vehicle speed="0.5"/>
  <current model="uniform" u="-2"/>
</mission>
