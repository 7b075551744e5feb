# Kubernetes Deployment + Service for setup-planner-server (docs/DEPLOY.md). It needs two Secrets
# made first (DEPLOY.md, "TLS and client authentication"): setup-planner-tls (kubernetes.io/tls:
# tls.crt, tls.key) and setup-planner-tokens (key `tokens`: the hashed token file).
# Replicas are stateless: every request carries its whole mesh. gRPC keeps one long-lived HTTP/2
# connection per client, so a plain ClusterIP (L4) Service pins each client to one pod; use a
# gRPC-aware (L7) balancer, a service mesh, or client-side round robin over the headless Service
# below (dns:///setup-planner-headless:50051 with the round_robin policy).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: setup-planner
  labels: {app: setup-planner}
spec:
  replicas: 3
  selector:
    matchLabels: {app: setup-planner}
  template:
    metadata:
      labels: {app: setup-planner}
    spec:
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001  # the Secrets' files are group-readable by the server
      volumes:
        - name: tls
          secret: {secretName: setup-planner-tls, defaultMode: 0440}
        - name: tokens
          secret: {secretName: setup-planner-tokens, defaultMode: 0440}
      containers:
        - name: server
          image: setup-planner:dev
          # 0.0.0.0 on purpose: the Service and the kubelet reach the pod on its own address. TLS
          # from the Secret (Kubernetes swaps rotated files in place; the server serves them to
          # new connections), a token for every planner call, one client at most half the calls.
          # The kubelet's gRPC probe speaks no TLS: health is also served in plaintext on 50052,
          # which answers nothing else and no Service exposes.
          args: ["--listen", "0.0.0.0:50051", "--tls-cert", "/etc/setup-planner/tls/tls.crt",
                 "--tls-key", "/etc/setup-planner/tls/tls.key",
                 "--auth-tokens", "/etc/setup-planner/tokens/tokens",
                 "--probe-listen", "0.0.0.0:50052", "--max-message-mb", "64",
                 "--max-concurrent", "4", "--max-concurrent-per-client", "2", "--max-faces", "5000000",
                 "--shutdown-grace-seconds", "20"]
          volumeMounts:
            - {name: tls, mountPath: /etc/setup-planner/tls, readOnly: true}
            - {name: tokens, mountPath: /etc/setup-planner/tokens, readOnly: true}
          ports:
            - {name: grpc, containerPort: 50051, protocol: TCP}
            - {name: probe, containerPort: 50052, protocol: TCP}
          # Native gRPC probes (Kubernetes >= 1.24) call grpc.health.v1.Health/Check, in plaintext.
          readinessProbe:
            grpc: {port: 50052, service: setupplanner.v1.SetupPlanner}
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            grpc: {port: 50052}
            initialDelaySeconds: 5
            periodSeconds: 15
            failureThreshold: 4
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 4Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
---
apiVersion: v1
kind: Service
metadata:
  name: setup-planner
spec:
  selector: {app: setup-planner}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, appProtocol: grpc}
---
# Headless: DNS returns every ready pod, for client-side round robin.
apiVersion: v1
kind: Service
metadata:
  name: setup-planner-headless
spec:
  clusterIP: None
  selector: {app: setup-planner}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, appProtocol: grpc}
