<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS configuration for mitl-coord on one host without multicast: a static peer
     list. The same file for the world and every agent; select it with the option
     "cyclone-config" (or CYCLONEDDS_URI=file://<path>) on every Cyclone process, with simple
     discovery on the command line (the file does the rest). The alternative needs no file:
     the option "discovery peers" on every process (mitl launch passes it on) makes the world
     take participant index 0 and the agents announce themselves to it alone, which also spares
     the agents announcing themselves to each other (docs/dds.md, Discovery for many processes).
     As in cyclone.xml, the transport sets the lease, the endpoint QoS and security in code. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <!-- "any": applies to whichever domain the process joins. -->
  <Domain Id="any">
    <General>
      <!-- Nothing multicast: participant discovery (SPDP) goes unicast to the peers below,
           endpoint discovery and data unicast to the participants found. -->
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- Unicast discovery needs predictable ports: each participant takes the first free
           participant index of the host, i.e. ports 7400 + 250 domain + 10 + 2 index (and + 1),
           and sends its announcements to the ports of indices 0 .. MaxAutoParticipantIndex of
           every peer. So this bounds the mitl processes per host: 61 here (the world and 60
           robots); raise it for more, at the price of as many announcements per participant and
           SPDP interval. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
      <!-- As cyclone.xml: announcements every 100 ms, lease 2 s (the mitl processes set the
           lease as QoS anyway). -->
      <SPDPInterval>100 ms</SPDPInterval>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
    <!-- iceoryx shared memory off: needs a RouDi daemon (cyclone.xml). -->
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
