#pragma once
// CDR bytes back into samples: the bytes ReaderCallbacks::on_cdr passes and recordings hold (the
// 4-byte encapsulation header, then the data), decoded by the type's own DDS type support. For
// tools that replay samples of a type known at run time (`afford play`).
#include <cstddef>
#include <cstdint>
#include <memory>

#include <afford/core/message_traits.hpp>

namespace afford {

class CdrDecoder {
 public:
  explicit CdrDecoder(const TypeSupport& type);
  ~CdrDecoder();
  CdrDecoder(const CdrDecoder&) = delete;
  CdrDecoder& operator=(const CdrDecoder&) = delete;

  /// Decodes into `sample` (an object of the type: TypeSupport::make_sample). False when the bytes
  /// are no sample of the type (truncated, another type's).
  bool decode(const uint8_t* cdr, std::size_t size, void* sample);

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type_;
};

}  // namespace afford
