<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS configuration for mitl-coord on several hosts, or several network namespaces
     on one machine (the counterpart of udp_only.xml for Fast DDS; the two vendors may be mixed
     in one run). Select it with DdsConfig::cyclone_config, or CYCLONEDDS_URI=file://<path>, on
     every host. As in cyclone.xml, the transport sets the lease, the endpoint QoS and security
     in code. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <!-- "any": applies to whichever domain the process joins; a number would make Cyclone ignore
       the whole file on any other domain. -->
  <Domain Id="any">
    <General>
      <!-- Plain UDP over IPv4 (Cyclone's default, spelled out): every sample crosses the (virtual)
           network. Cyclone has no shared-memory path besides iceoryx, turned off below. -->
      <Transport>udp</Transport>
      <!-- Multicast for participant discovery (SPDP, 239.255.0.1) only; endpoint discovery and
           data go unicast, as with Fast DDS, so that nothing depends on multicast routing beyond
           the discovery group. On a Linux bridge set mcast_snooping 0. -->
      <AllowMulticast>spdp</AllowMulticast>
      <!-- No <Interfaces>: the interface is chosen automatically, which in a namespace with one
           veth (plus lo) is the veth. On a host with several networks, name the one the run uses:
           <Interfaces><NetworkInterface name="eth1"/></Interfaces> -->
    </General>
    <Discovery>
      <!-- Announcements every 100 ms instead of 30 s: shortens one of the Fast DDS / Cyclone
           start-up races from about 1 s to 0.1 s (see cyclone.xml). -->
      <SPDPInterval>100 ms</SPDPInterval>
      <!-- Participant lease 2 s (udp_only.xml's); the mitl processes set it as QoS anyway. -->
      <LeaseDuration>2 s</LeaseDuration>
      <!-- Without multicast, list the hosts instead, and replace AllowMulticast above by false.
           Unicast discovery needs predictable ports: ParticipantIndex auto gives each participant
           of a host the first free index, i.e. ports 7400 + 250 domain + 10 + 2 index (the same
           mapping as Fast DDS, whose initial peers can then list these hosts too). Cyclone sends
           its announcements to indices 0 .. MaxAutoParticipantIndex on every peer, so raise it
           to the number of mitl processes on the busiest host.
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="10.0.0.1"/>
        <Peer Address="10.0.0.2"/>
        <Peer Address="10.0.0.3"/>
      </Peers>
      -->
    </Discovery>
    <!-- iceoryx shared memory off: needs a RouDi daemon, and would bypass the network. -->
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
