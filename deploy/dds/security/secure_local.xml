<?xml version="1.0" encoding="UTF-8" ?>
<!-- mitl-coord Fast DDS profile for DDS Security runs on one host: give it to `mitl launch`
     (option profile) together with the security directory.

     Why: Fast DDS 2.9.1 (Debian bookworm) matches a newly discovered participant's builtin
     handshake endpoints through one shared temporary ReaderProxyData / WriterProxyData in
     SecurityManager::match_builtin_endpoints, without a lock (fixed upstream in 2.9.2, PR #3362).
     With the built-in transports a participant's SPDP announcements arrive on several receive
     threads at once (UDP multicast, UDP unicast, shared memory), so two discoveries can run
     concurrently, and then one remote's stateless handshake reader or writer is never matched
     (the other's is added twice: "Attempting to add existing reader"). That pair's
     authentication handshake never completes, however often it is resent: the world drops the
     robot after 30 s ("agents not ready"). Measured 2026-12-16 (2 cores, load 3-12), stalled
     secure launches: built-in transports 16 of 202, udp_only.xml (UDP multicast and unicast: still
     two receive threads) 1 of 30, this profile 0 of 122, and 0 of 60 runs of
     tests/integration/dds_rogue_test.cpp's SecureRunShutsTheRogueOut, which uses it.

     What: UDPv4 only, no shared memory, no multicast. Every participant's discovery and
     handshake traffic arrives on its one metatraffic unicast socket (the well-known port of its
     participant id, announced as 127.0.0.1), hence on one thread, so the discoveries of one
     participant never run concurrently. Peers are found by announcing to the well-known ports of
     participant ids 0..31 on 127.0.0.1 (maxInitialPeersRange): enough for the world, a robot per
     id and a few others on the same domain. A participant with the built-in transports (such as
     mitl-rogue) still discovers the run's participants and is still refused by authentication.
     One host only: on several hosts the same idea needs each host's address in
     metatrafficUnicastLocatorList and defaultUnicastLocatorList and every host's in
     initialPeersList (not measured). Lease 2 s as in ../default.xml. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mitl_secure_local_udpv4</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="mitl_secure_local_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>mitl_secure_local_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <!-- Given explicitly (port 0: the participant id's well-known port), so that Fast DDS
               creates no metatraffic multicast locator, hence no second receive thread. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="mitl_secure_local_writer" is_default_profile="true">
      <qos>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="mitl_secure_local_reader" is_default_profile="true">
      <qos>
        <!-- No reader lease (see ../default.xml). -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
