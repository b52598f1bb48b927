<?xml version="1.0" encoding="UTF-8" ?>
<!-- mitl-coord Fast DDS profile with Fast DDS's built-in transports (shared memory between
     processes of one host, UDPv4 otherwise; without a profile mitl's processes use UDPv4 only,
     docs/design.md §3a: a robot SIGSTOPped inside its shared-memory port's lock stalls every
     send of the processes that talk to it), participant and writer liveliness lease 2 s announced every
     0.5 s, so that a kill -9'd robot is declared lost after about 2 s (Fast DDS default: 20 s).
     Use: MITL_DDS_PROFILE=deploy/dds/default.xml, or DdsConfig::profile_file.
     Profile names are unique across the files in this directory so that several can be loaded
     into one process. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="mitl_default_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="mitl_default_writer" is_default_profile="true">
      <qos>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="mitl_default_reader" is_default_profile="true">
      <qos>
        <!-- No reader lease: an infinite requested lease accepts any writer's lease
             (offered <= requested) and re-arms no timer per sample; a lost peer is found by
             the participant lease, which unmatches its endpoints. -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
