# GL plumbing (context backends, loader, handles, programs) lives here.
