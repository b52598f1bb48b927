<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS configuration for mitl-coord on several hosts (or network namespaces) without
     multicast: a static peer list, the counterpart of discovery_server_hosts.xml for Fast DDS.
     EDIT: list every host of the run below (the world's and the robots'). The same file on
     every host and for every process, with simple discovery on the command line. Without a file:
     the options "discovery peers" and "discovery-address <world's host>" on every process,
     which need only the world's host (deploy/dds/README.md). As in cyclone.xml, the transport
     sets the lease, the endpoint QoS and security in code. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <!-- Plain UDP over IPv4, nothing multicast (cyclone_hosts.xml still uses multicast for
           participant discovery). On a host with several networks, name the one the run uses:
           <Interfaces><NetworkInterface name="eth1"/></Interfaces> -->
      <Transport>udp</Transport>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- Ports 7400 + 250 domain + 10 + 2 index on each host, index the first free one there;
           announcements go to indices 0 .. MaxAutoParticipantIndex of every peer, so raise it
           to the number of mitl processes on the busiest host. Let UDP 7400 + 250 domain ...
           + 249 through between the hosts. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="10.0.0.1"/>
        <Peer Address="10.0.0.2"/>
        <Peer Address="10.0.0.3"/>
      </Peers>
      <SPDPInterval>100 ms</SPDPInterval>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
