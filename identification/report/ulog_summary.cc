#include "identification/report/ulog_summary.h"

namespace heli {
namespace ident {
namespace {

using Json = nlohmann::ordered_json;

Json ValueJson(const UlogValue& v) { return v.is_number ? Json(v.number) : Json(v.text); }

Json TopicJson(const UlogTopic& t) {
  Json fields = Json::array();
  for (const UlogField& f : t.fields) fields.push_back({{"name", f.name}, {"type", UlogTypeToString(f.type)}});
  const double rate = UlogTopicRateHz(t);
  Json j = {{"name", t.name}, {"multi_id", t.multi_id}, {"samples", t.samples}};
  j["rate_hz"] = rate > 0.0 ? Json(rate) : Json(nullptr);  // null: the time stamps do not advance
  j["first_time_s"] = t.timestamps_us.empty() ? Json(nullptr) : Json(UlogSeconds(t.timestamps_us.front()));
  j["last_time_s"] = t.timestamps_us.empty() ? Json(nullptr) : Json(UlogSeconds(t.timestamps_us.back()));
  j["fields"] = fields;
  return j;
}

}  // namespace

double UlogTopicRateHz(const UlogTopic& t) {
  if (t.timestamps_us.size() < 2 || t.timestamps_us.back() <= t.timestamps_us.front()) return 0.0;
  return static_cast<double>(t.timestamps_us.size() - 1) /
         UlogSeconds(t.timestamps_us.back() - t.timestamps_us.front());
}

Json UlogSummaryJson(const UlogFile& file) {
  Json j;
  j["file"] = file.path;
  j["file_size_bytes"] = file.file_size;
  j["version"] = file.version;
  j["start_time_s"] = UlogSeconds(file.start_timestamp_us);
  j["last_time_s"] = UlogSeconds(file.last_timestamp_us);
  j["compat_flags"] = file.compat_flags;
  j["incompat_flags"] = file.incompat_flags;
  j["appended_offsets"] = file.appended_offsets;
  Json info = Json::object(), multi = Json::object(), parameters = Json::object(), changes = Json::array();
  for (const UlogValue& v : file.info) info[v.key] = ValueJson(v);
  for (const UlogMultiInfo& m : file.multi_info) {
    Json lists = Json::array();
    for (const auto& list : m.values) {
      Json values = Json::array();
      for (const UlogValue& v : list) values.push_back(ValueJson(v));
      lists.push_back(values);
    }
    multi[m.key] = lists;
  }
  for (const UlogValue& v : file.parameters) parameters[v.key] = v.number;
  for (const UlogParameterChange& c : file.parameter_changes) {
    changes.push_back({{"time_s", UlogSeconds(c.timestamp_us)}, {"name", c.value.key}, {"value", c.value.number}});
  }
  j["info"] = info;
  j["multi_info"] = multi;
  j["parameters"] = {{"count", file.parameters.size()},
                     {"changes", changes},
                     {"defaults", file.default_parameters.size()},
                     {"values", parameters}};
  Json topics = Json::array();
  for (const UlogTopic& t : file.topics) topics.push_back(TopicJson(t));
  j["topics"] = topics;
  Json messages = Json::array();
  for (const UlogText& m : file.messages) {
    messages.push_back({{"time_s", UlogSeconds(m.timestamp_us)},
                        {"level", UlogLevelName(m.level)},
                        {"tag", m.tag < 0 ? Json(nullptr) : Json(m.tag)},
                        {"text", m.text}});
  }
  j["messages"] = messages;
  Json dropouts = Json::array();
  for (const UlogDropout& d : file.dropouts) {
    dropouts.push_back({{"time_s", UlogSeconds(d.timestamp_us)}, {"duration_ms", d.duration_ms}});
  }
  j["dropouts"] = {{"count", file.dropouts.size()}, {"total_ms", file.TotalDropoutMs()}, {"list", dropouts}};
  j["sync_messages"] = file.sync_messages;
  j["warnings"] = file.warnings;
  j["notes"] = file.notes;
  return j;
}

}  // namespace ident
}  // namespace heli
