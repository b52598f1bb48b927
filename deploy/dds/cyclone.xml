<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS configuration for mitl-coord on one host: the same settings as the Cyclone
     transport's built-in configuration (transport/cyclone/cyclone_participant.cpp), as a file
     to start from. Select it with DdsConfig::cyclone_config, or CYCLONEDDS_URI=file://<path>;
     a Cyclone process of a run can then share the domain with Fast DDS processes using
     default.xml. What the transport sets in code whatever this file says: the participant
     lease and the writers' liveliness lease (QoS, from DdsConfig::lease), the endpoints' QoS
     (RELIABLE, VOLATILE / TRANSIENT_LOCAL, KEEP_LAST 32, XCDR1) and DDS Security (from
     DdsConfig::security_dir). One bad element makes Cyclone refuse the whole file (it says which
     on stderr). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <!-- "any": applies to whichever domain the process joins (its domain id). A number here makes
       Cyclone ignore the entire file when the process uses another domain. -->
  <Domain Id="any">
    <!-- No <General><Interfaces>: Cyclone picks the interface itself (the first multicast-capable,
         non-loopback one, else loopback), and multicast as the interface allows: SPDP discovery
         goes to 239.255.0.1 and reaches every process on the host. -->
    <Discovery>
      <!-- Each participant announces itself every 100 ms instead of every 30 s. A Fast DDS
           participant that starts after a Cyclone one ignores Cyclone's first (directed) reply
           and otherwise waits for Cyclone's next announcement, about a second (the start-up
           races of shared/notes/dds.md); with 100 ms it matched every topic within 0.1 s in 10 of
           10 runs. The other race (Fast DDS announcing its endpoints before Cyclone knows its
           participant, when a Cyclone process joins running Fast DDS ones) is repaired only by
           Fast DDS's next endpoint-discovery heartbeat, 1 s later, whatever this says. -->
      <SPDPInterval>100 ms</SPDPInterval>
      <!-- Participant lease 2 s, as Fast DDS's default.xml: a kill -9 is noticed after 2 s. The
           mitl processes set their lease as QoS (DdsConfig::lease), which takes precedence; this
           value is for other Cyclone tools on the domain (ddsperf, a debugging subscriber). -->
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
    <!-- Debian's Cyclone is built with iceoryx shared memory, which needs a running RouDi daemon
         and bypasses the network (so the run's traffic could not be observed or delayed). -->
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
