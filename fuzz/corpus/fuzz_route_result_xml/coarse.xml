<?xml version="1.0"?>
<auvplan_result version="1" mission="paper-meandering-jet-coarse" status="ok">
  <summary depart_time="0" arrival_time="8.1278307648445018" travel_time="8.1278307648445018" distance="10.749751402319964" legs="8" />
  <stats algorithm="astar" executor="serial" level="expansion" workers="1" grid_nodes="144" nodes_dropped="0" nodes_expanded="33" edges_evaluated="754" profile_evaluations="15080" integration_steps="409932" dispatch_rounds="33" lookahead="1" lookahead_mode="batch" lookahead_hits="0" search_seconds="4.1131803079999996" total_seconds="4.1149129010000003" />
  <profiles>
    <profile index="0" climb_to="0" dive_to="200" />
    <profile index="1" climb_to="0" dive_to="170" />
    <profile index="2" climb_to="0" dive_to="140" />
    <profile index="3" climb_to="0" dive_to="110" />
    <profile index="4" climb_to="0" dive_to="80" />
    <profile index="5" climb_to="0" dive_to="50" />
    <profile index="6" climb_to="13.333333333333334" dive_to="200" />
    <profile index="7" climb_to="13.333333333333334" dive_to="170" />
    <profile index="8" climb_to="13.333333333333334" dive_to="140" />
    <profile index="9" climb_to="13.333333333333334" dive_to="110" />
    <profile index="10" climb_to="13.333333333333334" dive_to="80" />
    <profile index="11" climb_to="26.666666666666668" dive_to="200" />
    <profile index="12" climb_to="26.666666666666668" dive_to="170" />
    <profile index="13" climb_to="26.666666666666668" dive_to="140" />
    <profile index="14" climb_to="26.666666666666668" dive_to="110" />
    <profile index="15" climb_to="26.666666666666668" dive_to="80" />
    <profile index="16" climb_to="40" dive_to="200" />
    <profile index="17" climb_to="40" dive_to="170" />
    <profile index="18" climb_to="40" dive_to="140" />
    <profile index="19" climb_to="40" dive_to="110" />
  </profiles>
  <route>
    <leg from_x="0" from_y="0" to_x="0.80000000000000004" to_y="0" depart="0" arrive="0.89047204489750076" profile="5" climb_to="0" dive_to="50" heading="90" ground_speed="0.89839990439237805" length="0.80000000000000004" />
    <leg from_x="0.80000000000000004" from_y="0" to_x="3.2000000000000002" to_y="-0.79999999999999982" depart="0.89047204489750076" arrive="2.9816600649900287" profile="5" climb_to="0" dive_to="50" heading="88.296564668259208" ground_speed="1.2097535486181523" length="2.5298221281347035" />
    <leg from_x="3.2000000000000002" from_y="-0.79999999999999982" to_x="4" to_y="-0.79999999999999982" depart="2.9816600649900287" arrive="3.5922364367775796" profile="11" climb_to="26.666666666666668" dive_to="200" heading="28.314709400744277" ground_speed="1.3102374034846511" length="0.79999999999999982" />
    <leg from_x="4" from_y="-0.79999999999999982" to_x="4.8000000000000007" to_y="-0.79999999999999982" depart="3.5922364367775796" arrive="4.1467496005698825" profile="11" climb_to="26.666666666666668" dive_to="200" heading="76.909345226853006" ground_speed="1.4427069585306487" length="0.80000000000000071" />
    <leg from_x="4.8000000000000007" from_y="-0.79999999999999982" to_x="6.4000000000000004" to_y="0" depart="4.1467496005698825" arrive="5.3650155728293232" profile="11" climb_to="26.666666666666668" dive_to="200" heading="48.224915641206117" ground_speed="1.4683611154977565" length="1.7888543819998313" />
    <leg from_x="6.4000000000000004" from_y="0" to_x="8" to_y="0.80000000000000071" depart="5.3650155728293232" arrive="6.6051359967433285" profile="5" climb_to="0" dive_to="50" heading="89.423376233532395" ground_speed="1.4424844132104042" length="1.7888543819998317" />
    <leg from_x="8" from_y="0.80000000000000071" to_x="8.8000000000000007" to_y="0.80000000000000071" depart="6.6051359967433285" arrive="7.1639154189913459" profile="5" climb_to="0" dive_to="50" heading="115.82407828191045" ground_speed="1.4316919488221889" length="0.80000000000000071" />
    <leg from_x="8.8000000000000007" from_y="0.80000000000000071" to_x="10" to_y="0" depart="7.1639154189913459" arrive="8.1278307648445018" profile="5" climb_to="0" dive_to="50" heading="150.85374621271052" ground_speed="1.4962107579157737" length="1.4422205101855956" />
  </route>
</auvplan_result>
