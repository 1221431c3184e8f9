#pragma once
// QoS of each topic family (see topics.hpp). A data_writer / data_reader profile in the loaded XML
// whose name is the topic name ("flydar/imu") replaces the code default for that topic.
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <string_view>

namespace flydar::dds {

struct EndpointOptions {
  int depth = 0;             // history depth; 0 = the topic's default
  bool best_effort = false;  // e.g. a ground reader over a lossy radio link
  bool from_profile = true;  // look for an XML profile named after the topic
  // Writers: Fast DDS's publisher thread sends instead of write(); samples written in a burst
  // then leave in one datagram per reader (one wake-up at each reader instead of one per sample).
  bool async_publish = false;
  double heartbeat_period_s = 0.0;  // writers: reliable heartbeat period, s; 0 = the default (Stream 0.1 s, others 3 s)
};

eprosima::fastdds::dds::DataWriterQos writer_qos(eprosima::fastdds::dds::Publisher* publisher, std::string_view topic,
                                                 const EndpointOptions& options);
eprosima::fastdds::dds::DataReaderQos reader_qos(eprosima::fastdds::dds::Subscriber* subscriber,
                                                 std::string_view topic, const EndpointOptions& options);

}  // namespace flydar::dds
