<?xml version="1.0" encoding="UTF-8" ?>
<!-- mitl-coord profile for several hosts, or several network namespaces on one machine:
     UDPv4 only (no shared memory, no data sharing), so that every sample really crosses the
     (virtual) network and the experiment sees its delays. SPDP discovery uses multicast; on a
     Linux bridge set mcast_snooping 0. Without multicast, add initialPeersList entries or use
     the Discovery Server (shared/notes/dds.md). Lease 2 s as in default.xml. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mitl_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="mitl_udp_only_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>mitl_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="mitl_udp_only_writer" is_default_profile="true">
      <qos>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="mitl_udp_only_reader" is_default_profile="true">
      <qos>
        <!-- No reader lease: an infinite requested lease accepts any writer's lease
             (offered <= requested) and re-arms no timer per sample; a lost peer is found by
             the participant lease, which unmatches its endpoints. -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
