behavior_name=goto_list
# goto_l10.ma: route of mission "lofoten-roms" (part 1 of 3), written by auvplan 0.1.0
# waypoints 1-4 of 10 (lon lat, [-]DDDMM.MMMM); depart 2016-02-02T12:00:00Z, arrive 2016-02-02T21:07:59Z
# auvplan start: 1327.0000 6657.0000
# next file: goto_l11.ma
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
1325.7150 6658.7573  # 1: arrive 2016-02-02T15:04:53Z, yo10.ma (climb 0 m, dive 51.0445 m), legs 0
1325.7264 6700.9093  # 2: arrive 2016-02-02T18:09:32Z, yo11.ma (climb 13.3333 m, dive 64.0089 m), legs 1-2
1325.7321 6701.9853  # 3: arrive 2016-02-02T19:40:36Z, yo12.ma (climb 0 m, dive 78.0258 m), legs 3
1325.7378 6703.0613  # 4: arrive 2016-02-02T21:07:59Z, yo13.ma (climb 40 m, dive 100.032 m), legs 4
<end:waypoints>
