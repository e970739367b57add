<?xml version="1.0"?>
<auvplan_result version="1" mission="lofoten-roms" status="ok">
  <geo origin_lon="13.300000000000001" origin_lat="67.074999999999989" start_epoch="1454414400" start_utc="2016-02-02T12:00:00.000Z" />
  <summary depart_time="0" arrival_time="105137.34290255595" travel_time="105137.34290255595" distance="38845.40401790836" legs="12" />
  <stats algorithm="astar" executor="serial" level="expansion" workers="1" grid_nodes="839" nodes_dropped="261" nodes_expanded="247" edges_evaluated="4259" profile_evaluations="85180" integration_steps="486169" dispatch_rounds="247" lookahead="1" lookahead_mode="batch" lookahead_hits="0" search_seconds="10.553621383999999" total_seconds="11.5006833" />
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
    <leg from_x="6556.4119124995696" from_y="-13932.351654721424" to_x="5613.5641592235843" to_y="-10668.255160793662" depart="0" arrive="11092.82370519862" profile="0" climb_to="0" dive_to="51.04445156564725" heading="314.7401098944423" ground_speed="0.30628282987511085" length="3397.5414357339455" from_lon="13.449999999999999" from_lat="66.950000000000017" to_lon="13.428583482827515" to_lat="66.979287641634528" depart_utc="2016-02-02T12:00:00.000Z" arrive_utc="2016-02-02T15:04:52.824Z" />
    <leg from_x="5613.5641592235843" from_y="-10668.255160793662" to_x="5613.5641592235843" to_y="-8668.2551607936621" depart="11092.82370519862" arrive="16601.260267872469" profile="6" climb_to="13.333333333333334" dive_to="64.008881157297083" heading="322.25373663960335" ground_speed="0.36307942866263682" length="2000" from_lon="13.428583482827515" from_lat="66.979287641634528" to_lon="13.428678182054869" to_lat="66.997221334302083" depart_utc="2016-02-02T15:04:52.824Z" arrive_utc="2016-02-02T16:36:41.260Z" />
    <leg from_x="5613.5641592235843" from_y="-8668.2551607936621" to_x="5613.5641592235843" to_y="-6668.2551607936621" depart="16601.260267872469" arrive="22172.239735511419" profile="6" climb_to="13.333333333333334" dive_to="64.008881157297083" heading="318.62143418082212" ground_speed="0.35900329764590294" length="2000" from_lon="13.428678182054869" from_lat="66.997221334302083" to_lon="13.428773033485298" to_lat="67.015154986121573" depart_utc="2016-02-02T16:36:41.260Z" arrive_utc="2016-02-02T18:09:32.240Z" />
    <leg from_x="5613.5641592235843" from_y="-6668.2551607936621" to_x="5613.5641592235843" to_y="-4668.2551607936621" depart="22172.239735511419" arrive="27636.380226295892" profile="0" climb_to="0" dive_to="78.025773667826343" heading="317.06467288500716" ground_speed="0.36602279962843065" length="2000" from_lon="13.428773033485298" from_lat="67.015154986121573" to_lon="13.428868037474174" to_lat="67.033088597117612" depart_utc="2016-02-02T18:09:32.240Z" arrive_utc="2016-02-02T19:40:36.380Z" />
    <leg from_x="5613.5641592235843" from_y="-4668.2551607936621" to_x="5613.5641592235843" to_y="-2668.2551607936621" depart="27636.380226295892" arrive="32879.006760056393" profile="16" climb_to="40" dive_to="100.03181651712134" heading="319.80325962219359" ground_speed="0.38148816955027576" length="2000" from_lon="13.428868037474174" from_lat="67.033088597117612" to_lon="13.428963194377978" to_lat="67.051022167314883" depart_utc="2016-02-02T19:40:36.380Z" arrive_utc="2016-02-02T21:07:59.007Z" />
    <leg from_x="5613.5641592235843" from_y="-2668.2551607936621" to_x="5613.5641592235843" to_y="-668.25516079366207" depart="32879.006760056393" arrive="37907.130583370941" profile="5" climb_to="0" dive_to="50" heading="320.9221597469151" ground_speed="0.39776267854151537" length="2000" from_lon="13.428963194377978" from_lat="67.051022167314883" to_lon="13.429058504554311" to_lat="67.06895569673803" depart_utc="2016-02-02T21:07:59.007Z" arrive_utc="2016-02-02T22:31:47.131Z" />
    <leg from_x="5613.5641592235843" from_y="-668.25516079366207" to_x="3613.5641592235843" to_y="5331.7448392063379" depart="37907.130583370941" arrive="55361.471708884288" profile="6" climb_to="13.333333333333334" dive_to="115.00549349935909" heading="302.32481668358855" ground_speed="0.36234855700694624" length="6324.555320336759" from_lon="13.429058504554311" from_lat="67.06895569673803" to_lon="13.383262285347437" to_lat="67.122786696177712" depart_utc="2016-02-02T22:31:47.131Z" arrive_utc="2016-02-03T03:22:41.472Z" />
    <leg from_x="3613.5641592235843" from_y="5331.7448392063379" to_x="1613.5641592235843" to_y="7331.7448392063379" depart="55361.471708884288" arrive="63453.545582501109" profile="5" climb_to="0" dive_to="50" heading="290.58511236246932" ground_speed="0.34953056150017586" length="2828.4271247461902" from_lon="13.383262285347437" from_lat="67.122786696177712" to_lon="13.337206686156202" to_lat="67.140737470870761" depart_utc="2016-02-03T03:22:41.472Z" arrive_utc="2016-02-03T05:37:33.546Z" />
    <leg from_x="1613.5641592235843" from_y="7331.7448392063379" to_x="-386.43584077641572" to_y="9331.7448392063379" depart="63453.545582501109" arrive="70938.998097394753" profile="5" climb_to="0" dive_to="50" heading="296.05728644955019" ground_speed="0.37785653160160049" length="2828.4271247461902" from_lon="13.337206686156202" from_lat="67.140737470870761" to_lon="13.291082677876103" to_lat="67.158674922750535" depart_utc="2016-02-03T05:37:33.546Z" arrive_utc="2016-02-03T07:42:18.998Z" />
    <leg from_x="-386.43584077641572" from_y="9331.7448392063379" to_x="-4386.4358407764157" to_y="11331.744839206338" depart="70938.998097394753" arrive="82979.027437015015" profile="5" climb_to="0" dive_to="50" heading="281.8244354287944" ground_speed="0.37143895823269057" length="4472.1359549995796" from_lon="13.291082677876103" from_lat="67.158674922750535" to_lon="13.19870431293282" to_lat="67.17657645639899" depart_utc="2016-02-03T07:42:18.998Z" arrive_utc="2016-02-03T11:02:59.027Z" />
    <leg from_x="-4386.4358407764157" from_y="11331.744839206338" to_x="-10386.435840776416" to_y="13331.744839206338" depart="82979.027437015015" arrive="98967.651176555737" profile="5" climb_to="0" dive_to="50" heading="281.04892365169371" ground_speed="0.39556596135887512" length="6324.555320336759" from_lon="13.19870431293282" from_lat="67.17657645639899" to_lon="13.059969406580935" to_lat="67.194361963985543" depart_utc="2016-02-03T11:02:59.027Z" arrive_utc="2016-02-03T15:29:27.651Z" />
    <leg from_x="-10386.435840776416" from_y="13331.744839206338" to_x="-12978.340132394256" to_y="13971.791615223512" depart="98967.651176555737" arrive="105137.34290255595" profile="5" climb_to="0" dive_to="50" heading="282.8020077261728" ground_speed="0.43272206385256984" length="2669.7617370089338" from_lon="13.059969406580935" from_lat="67.194361963985543" to_lon="13" to_lat="67.200000000000003" depart_utc="2016-02-03T15:29:27.651Z" arrive_utc="2016-02-03T17:12:17.343Z" />
  </route>
</auvplan_result>
