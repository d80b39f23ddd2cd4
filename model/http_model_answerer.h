#pragma once
// The Answerer that puts E-SocialNav (model/esocialnav.h) behind the chat server: one query ->
// EsocialnavModel::ask over the query's image and questions with the query's generation
// settings. Needs an image (400 otherwise). Torch-free; not thread-safe by itself (ChatServer
// serialises calls).
#include "model/esocialnav.h"
#include "model/http_server.h"

namespace socnav::model {

// `model` must outlive the returned function.
Answerer esocialnav_answerer(EsocialnavModel& model);

}  // namespace socnav::model
