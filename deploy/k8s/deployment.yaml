# quadify-server, three replicas. Sizing (deploy/README.md has the arithmetic, from docs/PERFORMANCE.md): each pod
# converts 2 meshes at once on one core each (--threads 2 --core-threads 1), accepts meshes up to 1M triangles and
# admits at most 4M triangles converting or queued (--max-inflight-triangles): at about 240 bytes per triangle
# converting and 50 queued, the worst case is about 0.6 GB, and the server keeps its peak, so the limit is 1 GiB.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: quadify
  labels:
    app.kubernetes.io/name: quadify
spec:
  replicas: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: quadify
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: quadify
    spec:
      # SIGTERM: health turns NOT_SERVING, admitted calls finish, then the server exits. The longest admitted work is
      # one conversion queued behind another, each up to ~65 s (optimal pairing at 1M triangles): 180 s covers it.
      terminationGracePeriodSeconds: 180
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 65534  # the image's USER (nobody)
        runAsGroup: 65534
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: quadify
      containers:
        - name: quadify-server
          image: quadify:latest  # scripts/container-image's tag; set your registry's with kustomize `images:`
          imagePullPolicy: IfNotPresent
          command: ["/usr/local/bin/quadify-server"]
          args:
            - --listen=0.0.0.0:50051
            - --threads=2
            - --core-threads=1
            - --max-triangles=1000000
            - --max-queue=2
            - --max-inflight-triangles=4000000
            # GOAWAY after 5 minutes: clients reconnect, re-resolve the headless Service and reach new replicas.
            - --max-connection-age=300
            # calls on an aged connection may run this long: at least the longest conversion
            - --max-connection-age-grace=150
            # fault in the heap one 1M-triangle call needs before reporting SERVING (README, "Start-up and readiness")
            - --prefault-mb=256
            - --log-level=info
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 1Gi
          # Kubernetes' own gRPC probes (grpc.health.v1, plaintext). Ready means the converter serves; the server
          # answers health on gRPC's threads, so a long conversion (on a worker) does not fail the liveness probe;
          # small ones (up to --inline-max-triangles, 4096 by default) convert on those threads and can delay a probe
          # under a flood of them by about a queued call's wait, far within timeoutSeconds. Both names answer
          # NOT_SERVING until the warm-up (--prefault-mb) is done, a fraction of a second after start: the first
          # probe, a second in, finds the pod warm, and the Service sends it calls only then.
          readinessProbe:
            grpc:
              port: 50051
              service: quadify.v1.MeshConverter
            initialDelaySeconds: 1
            periodSeconds: 5
            failureThreshold: 2
            timeoutSeconds: 5
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            failureThreshold: 3
            timeoutSeconds: 5
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
