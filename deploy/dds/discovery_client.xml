<?xml version="1.0" encoding="UTF-8" ?>
<!-- mitl-coord Fast DDS profile for the AGENTS under the Discovery Server, one host (built-in
     transports, as default.xml). Every agent is a client of the world's server on
     127.0.0.1:11811 (discovery_server.xml): it announces itself there only, never by
     multicast, and learns of the world alone. Give it to every agent as its profile
     (deploy/dds/README.md). The options "discovery server" and "discovery-address" set the same
     in code. Lease 2 s as in default.xml. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="mitl_ds_client_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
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
    <data_writer profile_name="mitl_ds_client_writer" is_default_profile="true">
      <qos>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="mitl_ds_client_reader" is_default_profile="true">
      <qos>
        <!-- No reader lease, as in default.xml: a lost peer is found by the participant lease. -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
