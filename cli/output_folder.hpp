#pragma once
// The folder a flight writes its outputs into (`cinemesh run --out`, `cinemesh fly --out`),
// checked before anything flies: a flight of minutes must not end in a folder it cannot
// write, nor mix its files with an earlier flight's.

#include <filesystem>
#include <initializer_list>
#include <string>

namespace cinemesh::cli {

/// Makes @p out (created when missing) ready for a flight's outputs: a folder this process
/// can write into, and empty unless @p force (then files of the same name are replaced and
/// the others stay). Throws std::invalid_argument naming the folder and what is wrong.
void prepare_output_folder(const std::filesystem::path& out, bool force);

/// Those of @p names (files or folders, "logs/" for a folder) that are in @p out, joined by
/// ", ": what a flight says it wrote is what is there.
std::string present_in(const std::filesystem::path& out, std::initializer_list<const char*> names);

}  // namespace cinemesh::cli
