<?xml version="1.0" encoding="UTF-8" ?>
<!-- mitl-coord Fast DDS profile for the AGENTS under the Discovery Server, several hosts or
     network namespaces: UDPv4 only, as udp_only.xml. EDIT: replace 10.0.0.1 by the address
     of the world's host (discovery_server_hosts.xml). Every agent announces itself to the
     world's server alone, by unicast. Give it to every agent as its profile
     (deploy/dds/README.md). The same in code: udp_only.xml with the options "discovery server"
     and "discovery-address 10.0.0.1:11811". Lease 2 s. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mitl_ds_client_hosts_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="mitl_ds_client_hosts_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>mitl_ds_client_hosts_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>10.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <!-- A client its server has not answered yet announces itself again after this
                 (default 450 ms): agents start with the world, often before it listens. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>100000000</nanosec></clientAnnouncementPeriod>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="mitl_ds_client_hosts_writer" is_default_profile="true">
      <qos>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="mitl_ds_client_hosts_reader" is_default_profile="true">
      <qos>
        <!-- No reader lease, as in default.xml: a lost peer is found by the participant lease. -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
