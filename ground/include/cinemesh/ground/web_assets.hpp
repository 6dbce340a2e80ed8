#pragma once
/// @file
/// The web console's files (ground/web/), compiled into the program: it serves them
/// with no file to install and nothing fetched from elsewhere.

#include <optional>
#include <string_view>

namespace cinemesh::ground {

struct WebAsset {
  std::string_view content_type;
  std::string_view body;
};

/// The file served at @p path ("/index.html", "/console.js", "/console.css"), or nullopt.
std::optional<WebAsset> web_asset(std::string_view path);

}  // namespace cinemesh::ground
