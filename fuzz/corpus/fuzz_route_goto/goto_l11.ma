behavior_name=goto_list
# goto_l11.ma: route of mission "lofoten-roms" (part 2 of 3), written by auvplan 0.1.0
# waypoints 5-8 of 10 (lon lat, [-]DDDMM.MMMM); depart 2016-02-02T21:07:59Z, arrive 2016-02-03T11:02:59Z
# auvplan start: 1325.7378 6703.0613
# next file: goto_l12.ma
# after each waypoint: the yo file to fly to it (see dive_plan.txt of the yo export)
<start:b_arg>
    b_arg: num_legs_to_run(nodim) -2          # -2: traverse the list once, stop at the last
    b_arg: start_when(enum) 0                 # 0: BAW_IMMEDIATELY
    b_arg: list_stop_when(enum) 7             # 7: BAW_WHEN_WPT_DIST
    b_arg: initial_wpt(enum) -2               # -2: closest
    b_arg: num_waypoints(nodim) 4
    b_arg: list_when_wpt_dist(m) 10           # reached within this distance
<end:b_arg>
<start:waypoints>
1325.7435 6704.1373  # 5: arrive 2016-02-02T22:31:47Z, yo14.ma (climb 0 m, dive 50 m), legs 5
1322.9957 6707.3672  # 6: arrive 2016-02-03T03:22:41Z, yo15.ma (climb 13.3333 m, dive 115.005 m), legs 6
1317.4650 6709.5205  # 7: arrive 2016-02-03T07:42:19Z, yo14.ma (climb 0 m, dive 50 m), legs 7-8
1311.9223 6710.5946  # 8: arrive 2016-02-03T11:02:59Z, yo14.ma (climb 0 m, dive 50 m), legs 9
<end:waypoints>
