<?xml version="1.0" encoding="UTF-8" ?>
<!-- mitl-coord Fast DDS profile for the WORLD under the Discovery Server, several hosts or
     network namespaces: UDPv4 only, as udp_only.xml, so nothing depends on multicast at all.
     EDIT: replace 10.0.0.1 by the address of the world's host, here and in
     discovery_client_hosts.xml, and let UDP 11811 (and the domain's ports) through to it.
     The world's participant is the discovery server there; the agents
     (discovery_client_hosts.xml) announce themselves to it alone and learn of the world alone.
     Give it to the world alone as its profile (deploy/dds/README.md). The same in code, no file
     to edit: udp_only.xml with the options "discovery server" and "discovery-address
     10.0.0.1:11811" on every process. Lease 2 s. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mitl_ds_server_hosts_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="mitl_ds_server_hosts_participant" is_default_profile="true">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports>
          <transport_id>mitl_ds_server_hosts_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <!-- The server's own period (default 450 ms), as the transport sets it in code. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>100000000</nanosec></clientAnnouncementPeriod>
          </discovery_config>
          <!-- Discovery only; user data keeps the default locators (UDP). -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>10.0.0.1</address>
                <port>11811</port>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="mitl_ds_server_hosts_writer" is_default_profile="true">
      <qos>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="mitl_ds_server_hosts_reader" is_default_profile="true">
      <qos>
        <!-- No reader lease, as in default.xml: a lost peer is found by the participant lease. -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
