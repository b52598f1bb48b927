<?xml version="1.0" encoding="UTF-8" ?>
<!-- mitl-coord profile for tests: as default.xml but participant and writer lease 1 s,
     announced every 0.25 s, so that drop detection tests finish quickly. Too aggressive for a
     loaded machine or a real network: a busy process may miss its lease and be dropped. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="mitl_short_lease_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>1</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="mitl_short_lease_writer" is_default_profile="true">
      <qos>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="mitl_short_lease_reader" is_default_profile="true">
      <qos>
        <!-- No reader lease: an infinite requested lease accepts any writer's lease
             (offered <= requested) and re-arms no timer per sample; a lost peer is found by
             the participant lease, which unmatches its endpoints. -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
