<?xml version="1.0" encoding="UTF-8" ?>
<!-- mitl-coord Fast DDS profile for the WORLD under the Discovery Server, one host (built-in
     transports: shared memory between the processes, as default.xml). The world's participant
     is the server: it listens for discovery on 127.0.0.1:11811 and passes on to each agent
     (discovery_client.xml) only the participants it shares topics with, i.e. the world itself,
     so agents never hear of each other. Give it to the world alone, as its profile (mitl-world
     option "profile"); deploy/dds/README.md has the commands. The options "discovery server"
     and "discovery-address" of mitl launch, mitl-world and the agents set the same in code and
     need no file (mitl launch picks a free port). The prefix is the one `fastdds discovery -i 0`
     uses, so that tool's server can stand in for the world's. Lease 2 s as in default.xml. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="mitl_ds_server_participant" is_default_profile="true">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <!-- The server's own period (default 450 ms), as the transport sets it in code. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>100000000</nanosec></clientAnnouncementPeriod>
          </discovery_config>
          <!-- Discovery only; user data keeps the default locators (shared memory, UDP). -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
                <port>11811</port>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="mitl_ds_server_writer" is_default_profile="true">
      <qos>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="mitl_ds_server_reader" is_default_profile="true">
      <qos>
        <!-- No reader lease, as in default.xml: a lost peer is found by the participant lease. -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
