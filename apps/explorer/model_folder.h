// The `model` of an API request (issue 22): a model NAME as `lyapkit models` lists them
// (letters, digits, '_' and '-': never a path), or a FILE.toml given relative to the models
// folder the server was started with (`serve --models DIR`), which must stay inside that folder
// through every link.
#pragma once

#include <filesystem>
#include <string>

namespace lyapkit::explorer {

struct RequestedModel {
  std::string argument;  // what --model gets: the NAME, or the file's canonical absolute path
  std::string
      revision;  // a file's modification time (an edited file is a new request); "" for a NAME
};

// The model `value` names for `command`. `folder` is the canonical models folder, or empty when
// the server offers none. Throws ApiError 400 "COMMAND: model: ..." for an absolute path, a
// '..' component, a control character, a link or path leading outside the folder, anything but
// a regular FILE.toml in it, and any path when there is no folder. A NAME that is not shipped
// is left to the command (its message lists the models).
RequestedModel resolve_model(const std::string& command, const std::string& value,
                             const std::filesystem::path& folder);

}  // namespace lyapkit::explorer
