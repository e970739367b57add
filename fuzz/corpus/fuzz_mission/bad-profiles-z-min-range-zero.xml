<mission name="bad">
  <region xmin="0" xmax="10" ymin="-4" ymax="4"/>
  <start x="0" y="0" time="0"/>
  <goal x="10" y="0"/>
  <grid sectors="1" spacing="2"/>
  <vehicle speed="0.5"/>
  <current model="uniform"/>
  <dive_profiles z_min_range="0"/>
</mission>
