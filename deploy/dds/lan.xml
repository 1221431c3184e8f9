<?xml version="1.0" encoding="UTF-8"?>
<!--
  Flydar on one LAN (or one host): simple discovery over UDPv4 multicast, data over UDPv4 unicast.

    FASTRTPS_DEFAULT_PROFILES_FILE=deploy/dds/lan.xml flydar-<service> ...
    flydar-<service> --dds-profile deploy/dds/lan.xml ...

  UDPv4 only: the shared-memory transport is off because it bypasses the network (two network
  namespaces share /dev/shm, so it would hide link loss in tests) and dies with SIGBUS when /dev/shm
  is small. Domain: FLYDAR_DDS_DOMAIN (env) or 0; the XML does not set it.

  Topic QoS stays in the code (common/dds/src/qos.cpp, families in topics.hpp). To override one
  topic, add a <data_writer> or <data_reader> profile named after it; it replaces the code default
  completely, so state every policy, e.g. a best-effort map reader on a bad link:
    <data_reader profile_name="flydar/map">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability>
           <durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>flydar_udp_lan</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="flydar_lan" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>flydar_udp_lan</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <!-- A lost participant (e.g. the radio link drops) is forgotten after 10 s. -->
            <leaseDuration><sec>10</sec></leaseDuration>
            <!-- A restarted service finds the running set within ~1 s (Fast DDS default: 3 s
                 announcements, 5 initial ones 100 ms apart): one small message a second. -->
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- Every writer and reader: fast repair of lost samples on a lossy radio link. Fast DDS's
         default heartbeat period is 3 s, so one lost packet would delay a reliable topic by
         seconds; 100 ms bounds the repair delay. The code sets everything else per topic
         (common/dds/src/qos.cpp) on top of these defaults. -->
    <data_writer profile_name="flydar_writer_defaults_lan" is_default_profile="true">
      <times>
        <initialHeartbeatDelay><sec>0</sec><nanosec>10000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>5000000</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="flydar_reader_defaults_lan" is_default_profile="true">
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>5000000</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
