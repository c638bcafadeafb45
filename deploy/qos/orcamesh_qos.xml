<?xml version="1.0" encoding="UTF-8" ?>
<!-- orcamesh QoS profiles, one pair (writer, reader) per kind of topic. Loaded by the mesh
     library (orcamesh::mesh::Participant) before any entity is created; see README.md here.
     Participant settings (discovery, transports, buffers) are made in code from MeshConfig,
     so that the localhost-only default cannot be lost by a missing file. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- DEADLINE / LIVELINESS MATCHING RULE: a reader matches a writer only if the reader's
         requested deadline >= the writer's offered deadline and the reader's lease >= the
         writer's lease. So writers (sensor, control) OFFER 100 ms / 500 ms, and readers request
         200 ms / 500 ms (control) or nothing (sensor): a reader may override its deadline to
         any value >= 0.1 s and its lease to any value >= 0.5 s without losing the match. -->
    <!-- sensor: latest-value streams (camera images, odometry). Best effort, keep last 1,
         volatile: a writer never blocks and a slow reader only sees the newest sample.
         Writers offer a 100 ms deadline (images 30 Hz, odometry 60 Hz) and a 500 ms lease.
         LIVELINESS is MANUAL_BY_TOPIC on every writer: each sample asserts its writer's
         liveliness, so a writer that writes faster than its lease (every one here does, at
         >= 10 Hz against 500 ms) is kept alive without any extra message. AUTOMATIC liveliness
         would make every participant announce itself to every other one (WLP) at the
         announcement period: N^2 messages, about 10^4 per second in an 8-drone mesh of 35
         participants at 125 ms, which cost more CPU than the data (measured, see
         tests/multihost/README.md). A reader that requests AUTOMATIC (the least strict kind)
         matches it; a reader learns of a dead or silent writer within its lease. -->
    <data_writer profile_name="sensor_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration></liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="sensor_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- control: the control path (detections, relative states, preferred and commanded
         velocity, motion capture). Reliable, keep last 1 (the newest command wins; a full history
         replaces the oldest sample, so the writer does not block), writers offer a 100 ms
         deadline, readers request 200 ms (two writer periods; a miss means the stream stopped);
         liveliness asserted by each sample (MANUAL_BY_TOPIC, see sensor) with a 500 ms lease. The code may override
         deadline and lease per endpoint (EndpointOptions), within the matching rule above.
         HEARTBEATS (control, input and status writers): no heartbeat piggybacked on each sample,
         a heartbeat every 100 ms instead. A keep-last-1 history is full after every write, so
         Fast DDS piggybacks a heartbeat on every sample and every reader answers it with an
         ACKNACK: at 90 Hz, two more messages and about two more thread wake-ups per sample and
         reader, which cost more CPU than the samples themselves (8 drones on one host: 1.54
         cores in flight with piggybacks, 1.26-1.38 without; README.md, Scale on this machine). A sample
         lost on a lossy link is superseded by the next one; the newest is repaired within
         100 ms when none follows. -->
    <data_writer profile_name="control_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration></liveliness>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="control_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration></liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- watch_reader (EndpointOptions::profile): control's reader without a deadline or a
         lease, for a reader that judges the stream's health itself and acts on no DDS event
         (a pilot's motion capture: it counts its own blind views). Each sample restarts a
         reader's deadline timer and, for a MANUAL_BY_TOPIC writer, its lease timer: about
         2.4 more wake-ups of Fast DDS's event thread per sample, 240 per second for a pilot at
         100 Hz of motion capture. It matches every control writer (no deadline and an
         infinite lease ask less than any offer). -->
    <data_reader profile_name="watch_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- input: what a user feeds the mesh (preferred_velocity: a pilot, or a ROS 2 teleop node with
         rclcpp's default QoS: reliable, keep last 10, volatile, infinite deadline and lease).
         Writers as control. Readers ask no deadline and no lease (a ROS 2 default writer offers
         neither, and DDS refuses an offer weaker than the request); the reading service's node
         sees the input stop on its own clock (the avoidance hovers once it is stale, 0.3 s). -->
    <data_writer profile_name="input_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration></liveliness>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="input_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- status: reliable, transient local, keep last 1: a reader that joins late still gets
         the last value (camera info, avoidance status, mesh stats, configuration). -->
    <data_writer profile_name="status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
