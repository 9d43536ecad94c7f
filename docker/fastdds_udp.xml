<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS profile of the Hydrone PDSAC containers (FASTRTPS_DEFAULT_PROFILES_FILE).
     Fast DDS would use shared memory between participants it believes are on one host, but
     containers have separate IPC namespaces (/dev/shm), so discovery would succeed and no data
     would flow. UDPv4 only works between containers and between hosts alike. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>hydrone_udpv4</transport_id>
      <type>UDPv4</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="hydrone_udp_only" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>hydrone_udpv4</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
