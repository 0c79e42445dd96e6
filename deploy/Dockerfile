# navint in one image: every service, the tools (navint run/view/spy/discovery…) and the scenarios,
# built from source on Debian bookworm (CPU recognizer; the CUDA build needs NVIDIA's toolkit, which
# Debian does not package). Build from the repository root:
#   docker build -f deploy/Dockerfile -t navint .
# deploy/docker-compose.yml runs one container per service from it.

FROM debian:bookworm AS build
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      cmake ninja-build g++ pkg-config libfastrtps-dev fastddsgen default-jre-headless \
      libbullet-dev libspdlog-dev nlohmann-json3-dev libcli11-dev libgtest-dev libcpp-httplib-dev libeigen3-dev \
 && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /src/build -G Ninja -DCMAKE_BUILD_TYPE=Release -DNAVINT_BUILD_TESTS=OFF -DNAVINT_CUDA=OFF \
 && cmake --build /src/build --parallel "$(nproc)" \
 && strip /src/build/bin/*

FROM debian:bookworm
# The shared libraries the binaries link (and openssl for deploy/security/make_certs.sh).
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libfoonathan-memory0.7.2 libtinyxml2-9 libbullet3.24 libspdlog1.10 libfmt9 \
      libcpp-httplib0.11 libgomp1 openssl \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/build/bin/ /usr/local/bin/
# The binaries look for the scenarios, models and networks where they were built.
COPY scenarios /src/scenarios
COPY deploy /src/deploy
WORKDIR /src
