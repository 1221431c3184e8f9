<?xml version="1.0" encoding="UTF-8"?>
<!--
  TEMPLATE. Flydar with DDS Security: PKI-DH authentication (certificates from the project CA),
  access control (signed governance + a signed permissions document per identity) and AES-GCM
  encryption of discovery, liveliness and data. Discovery: simple (multicast), as lan.xml.

  Make the material first (never committed; keys stay on the hosts that use them):
    deploy/security/make-security.sh /etc/flydar/security
  Then render this file once per service; ${...} fields come from the environment:
    FLYDAR_SECURITY_DIR   the make-security.sh output folder (default /etc/flydar/security)
    FLYDAR_SERVICE        the identity to use: a name from deploy/security/grants.txt
  The launcher does it per service when a set says `dds: profile_template: secure.xml` (it sets
  FLYDAR_SERVICE to the service's `identity`, default its name). By hand:
    FLYDAR_SECURITY_DIR=/etc/flydar/security FLYDAR_SERVICE=slam \
      flydar-launch render deploy/dds/secure.xml -o /run/flydar/slam.xml

  Layout of FLYDAR_SECURITY_DIR (see make-security.sh):
    ca/identity_ca.pem, ca/permissions_ca.pem     the CA certificate (one CA signs both)
    governance.p7s                                 signed governance (S/MIME)
    identities/NAME/cert.pem, key.pem, permissions.p7s
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>flydar_udp_secure</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="flydar_secure" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>flydar_udp_secure</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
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
        <propertiesPolicy>
          <properties>
            <!-- Authentication: PKI-DH -->
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>
              <value>file://${FLYDAR_SECURITY_DIR:-/etc/flydar/security}/ca/identity_ca.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name>
              <value>file://${FLYDAR_SECURITY_DIR:-/etc/flydar/security}/identities/${FLYDAR_SERVICE}/cert.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.private_key</name>
              <value>file://${FLYDAR_SECURITY_DIR:-/etc/flydar/security}/identities/${FLYDAR_SERVICE}/key.pem</value>
            </property>
            <!-- Access control: signed governance and permissions -->
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name>
              <value>file://${FLYDAR_SECURITY_DIR:-/etc/flydar/security}/ca/permissions_ca.pem</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.governance</name>
              <value>file://${FLYDAR_SECURITY_DIR:-/etc/flydar/security}/governance.p7s</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions</name>
              <value>file://${FLYDAR_SECURITY_DIR:-/etc/flydar/security}/identities/${FLYDAR_SERVICE}/permissions.p7s</value>
            </property>
            <!-- Cryptography: AES-GCM-GMAC -->
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
    <!-- Every writer and reader: fast repair of lost samples on a lossy radio link. Fast DDS's
         default heartbeat period is 3 s, so one lost packet would delay a reliable topic by
         seconds; 100 ms bounds the repair delay. The code sets everything else per topic
         (common/dds/src/qos.cpp) on top of these defaults. -->
    <data_writer profile_name="flydar_writer_defaults_secure" is_default_profile="true">
      <times>
        <initialHeartbeatDelay><sec>0</sec><nanosec>10000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>5000000</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="flydar_reader_defaults_secure" is_default_profile="true">
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>5000000</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
