// libFuzzer target: the web console's requests. Any bytes as an HTTP request head:
// a head it parses lies within the bytes and the limits, an error is a 4xx or 505
// with a message. Any bytes as a request body, against the request parsers: each
// answers settings or a 4xx with a message; settings it answers pass the same range
// check the planners apply.

#include "cinemesh/ground/http_server.hpp"
#include "cinemesh/ground/requests.hpp"

#include <cstdlib>
#include <string>

namespace {

void check(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cinemesh;
  const std::string body(reinterpret_cast<const char*>(data), size);
  ground::RequestContext context{3, {}};
  context.planner.lattice.follow_heading = size % 2 == 0;
  const ShotSettings current;
  ground::HttpLimits limits;
  limits.max_head_bytes = 512;  // small, so that the fuzzer reaches the limit
  limits.max_body_bytes = 64;
  const ground::HeadParse head = ground::parse_request_head(body, limits);
  if (const auto* parsed = std::get_if<ground::RequestHead>(&head)) {
    check(parsed->head_bytes <= size && parsed->head_bytes <= limits.max_head_bytes && parsed->content_length <= limits.max_body_bytes);
    check(!parsed->request.path.empty() && parsed->request.path.front() == '/' && parsed->request.headers.size() <= limits.max_headers);
  } else if (const auto* error = std::get_if<ground::HttpError>(&head)) {
    check(((error->status >= 400 && error->status < 500) || error->status == 505) && !error->message.empty());
  }
  for (const ground::MissionRequestResult& result : {ground::mission_request(body, context), ground::land_all_request(body)}) {
    if (const auto* error = std::get_if<ground::RequestError>(&result)) {
      check(error->status >= 400 && error->status < 500 && !error->message.empty());
    } else {
      const ground::MissionRequest& request = std::get<ground::MissionRequest>(result);
      check(names_a_drone(request.command) ? request.drone >= 0 && request.drone < context.cameras : request.drone == -1);
    }
  }
  for (const ground::RequestResult& result :
       {ground::settings_request(body, current, context), ground::pin_request(body, current, context)}) {
    if (const auto* error = std::get_if<ground::RequestError>(&result)) {
      check(error->status >= 400 && error->status < 500 && !error->message.empty());
    } else {
      check(check_shot_settings(std::get<ShotSettings>(result), context.cameras, context.planner).empty());
    }
  }
  // A replay request is refused with a 4xx, or is a steering within its bounds.
  const ground::ReplayRequestResult replay = ground::replay_request(body, ground::ReplaySteering{});
  if (const auto* error = std::get_if<ground::RequestError>(&replay)) {
    check(error->status >= 400 && error->status < 500 && !error->message.empty());
  } else {
    const ground::ReplaySteering& s = std::get<ground::ReplaySteering>(replay);
    check(s.rate >= 0.1 && s.rate <= 20.0 && s.step_s >= 0.0 && s.step_s <= 600.0 && (s.step_s == 0.0 || s.paused));
  }
  return 0;
}
