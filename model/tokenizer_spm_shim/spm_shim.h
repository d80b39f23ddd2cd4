#pragma once
// C interface of libsocnav_sentencepiece.so, the shim around Debian's libsentencepiece.
//
// Why a shim: libsentencepiece.so carries its own copy of protobuf-lite with exported symbols, and
// libtorch loads the system libprotobuf.so; in one process the two interpose each other and the
// program crashes before main(). So the model library never links sentencepiece: it loads this
// shim with dlmopen(LM_ID_NEWLM), a separate link-map namespace where sentencepiece, its protobuf
// and its own C++ runtime live apart from libtorch's. (RTLD_DEEPBIND alone is not enough: it binds
// sentencepiece to an uninitialised std::cerr when the executable copy-relocates it.)
// Only C types cross the boundary. Every function is noexcept.
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct socnav_spm socnav_spm;

// NULL on failure, with the reason in err (NUL-terminated, truncated to err_cap).
socnav_spm* socnav_spm_load(const char* path, char* err, size_t err_cap);
void socnav_spm_free(socnav_spm* spm);
int socnav_spm_piece_size(const socnav_spm* spm);
// which: 0 unk, 1 bos, 2 eos, 3 pad; -1 when disabled.
int socnav_spm_special_id(const socnav_spm* spm, int which);
int socnav_spm_is_control(const socnav_spm* spm, int id);
int socnav_spm_is_unknown(const socnav_spm* spm, int id);
int socnav_spm_piece_to_id(const socnav_spm* spm, const char* piece, size_t len);
// Copies up to cap bytes of the piece; returns its full length, or -1 for an invalid id.
long socnav_spm_id_to_piece(const socnav_spm* spm, int id, char* out, size_t cap);
// Returns the number of ids (copies up to cap of them), or -1 with err filled.
long socnav_spm_encode(const socnav_spm* spm, const char* text, size_t len, int* out, size_t cap,
                       char* err, size_t err_cap);
// Returns the decoded length (copies up to cap bytes), or -1 with err filled.
long socnav_spm_decode(const socnav_spm* spm, const int* ids, size_t n, char* out, size_t cap,
                       char* err, size_t err_cap);
// SentencePieceTrainer::Train(args); 0 on success, -1 with err filled.
int socnav_spm_train(const char* args, char* err, size_t err_cap);

#ifdef __cplusplus
}
#endif
