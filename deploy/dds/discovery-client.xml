<?xml version="1.0" encoding="UTF-8"?>
<!--
  TEMPLATE. Flydar over a link without multicast: every participant is a CLIENT of one Fast DDS
  discovery server; discovery and data both go over UDPv4 unicast.

  Fast DDS 2.9 XML has no variable substitution, so render this file first. The ${...} fields are
  filled from the environment (the form ${NAME:-default} gives a default):
    FLYDAR_DISCOVERY_ADDRESS   IPv4 address of the host running the server (required)
    FLYDAR_DISCOVERY_PORT      its UDP port (default 11811)
  Render it with the launcher (a service set's `dds: profile_template:` does it for every service)
  or by hand:
    FLYDAR_DISCOVERY_ADDRESS=10.77.0.1 flydar-launch render deploy/dds/discovery-client.xml -o /tmp/dds.xml
  Start the server on that host (server id 0 matches the prefix below):
    fastdds discovery -i 0 -l 10.77.0.1 -p 11811

  UDPv4 only (no shared memory), as in lan.xml. Domain: FLYDAR_DDS_DOMAIN (env) or 0.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>flydar_udp_client</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="flydar_discovery_client" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>flydar_udp_client</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <!-- The GUID prefix `fastdds discovery -i 0` uses. -->
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>${FLYDAR_DISCOVERY_ADDRESS}</address>
                      <port>${FLYDAR_DISCOVERY_PORT:-11811}</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <!-- How often a client that has not reached its server yet tries again. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>3</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- Every writer and reader: fast repair of lost samples on a lossy radio link. Fast DDS's
         default heartbeat period is 3 s, so one lost packet would delay a reliable topic by
         seconds; 100 ms bounds the repair delay. The code sets everything else per topic
         (common/dds/src/qos.cpp) on top of these defaults. -->
    <data_writer profile_name="flydar_writer_defaults_client" is_default_profile="true">
      <times>
        <initialHeartbeatDelay><sec>0</sec><nanosec>10000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>5000000</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="flydar_reader_defaults_client" is_default_profile="true">
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>5000000</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
